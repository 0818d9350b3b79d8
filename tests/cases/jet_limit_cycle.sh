#!/usr/bin/env bash
# data/jet_limit_cycle.dat (manual/gallery-control.md, "Attitude hold with
# on/off jets"): a rigid body (IZZ = I = 200 kg m^2) on one z rotation held by
# two 1 N jets on 1 m arms (torque T = 2 N m when both fire) through JETLOGIC
# (THRESH 0.01, HYST 0.0005, MINON 0.1 s, PERIOD 0.05 s), commanded by
# v = -(theta + 2 omega_meas), omega_meas a rate gyro with SLAG 0.05 s,
# SNOISE sigma 3e-5 rad/s held 0.05 s and SQUANT q = 1e-4 rad/s.
# References, all derived by hand from the cards (no Treetops output):
#   minimum impulse:  each firing lasts ceil(MINON/PERIOD) = 2 periods = 0.1 s
#                     and changes the rate by d_omega = T t_on / I = 1e-3 rad/s;
#                     started at omega0 = d_omega/2 the body coasts at exactly
#                     +-5e-4 rad/s (the minimum-impulse limit cycle, e.g. Wie,
#                     Space Vehicle Dynamics and Control, §7.5 / Sidi §10.3)
#   switching line:   a jet fires at the first sample with theta + 2 omega >=
#                     THRESH: theta_fire = 0.01 - 2*5e-4 = 0.009 rad, late by
#                     at most one sample's drift omega*PERIOD = 2.5e-5 rad, and
#                     the angle overshoots by omega^2 / (2 T/I) = 1.25e-5 rad
#                     during the pulse: peak |theta| <= 0.0090375 rad; gyro
#                     errors (q/2 + 4 sigma, times the gain 2) can only make it
#                     fire earlier, by at most 3.4e-4 rad
#   period:           half a cycle = 2 theta_fire / omega + t_on = 36.2 s
#   quantization:     every S2 is an integer multiple of q; in a coast the
#                     settled measurement sits exactly on the level 5q, so the
#                     output leaves it only when |sigma n| > q/2: a fraction
#                     2 (1 - Phi(q / (2 sigma))) = 0.0956 of the draws (Phi the
#                     standard normal distribution; one draw per row)
#   lag:              in the first 0.3 s the output is Q(omega0 (1 - e^{-t/tau})
#                     + noise): within q/2 + 4 sigma of omega0 (1 - e^{-t/tau})
#   energy:           ENERGY(0) = I omega0^2 / 2 = 2.5e-5 J; ENERGY - WORK constant
# Also: the deck is in writer form (treeset --rewrite gives the same bytes).
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
T=$(mktemp -d "${TMPDIR:-/tmp}/jet_limit_cycle.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
# check NAME AWK-CONDITION DETAIL-EXPR: evaluates over $T/j.csv (columns named c["..."])
check() {
    local out
    out=$(awk -F, -v name="$1" "
        NR == 1 { for (i = 1; i <= NF; ++i) c[\$i] = i; next }
        /^#/ { next }
        { t = \$1; q = \$(c[\"H1.Q1\"]); u = \$(c[\"H1.U1\"]); s = \$(c[\"S2\"]); a1 = \$(c[\"A1\"]); a2 = \$(c[\"A2\"])
          e = \$(c[\"ENERGY\"]); w = \$(c[\"WORK\"]) }
        $2" "$T/j.csv")
    case "$out" in PASS*) pass "$1 (${out#PASS })" ;; *) fail "$1" "${out#FAIL }" ;; esac
}

if "$BIN/treeset" --rewrite data/jet_limit_cycle.dat > "$T/rw.dat" 2> /dev/null && cmp -s "$T/rw.dat" data/jet_limit_cycle.dat; then
    pass jet_limit_cycle_writer_form
else fail jet_limit_cycle_writer_form "treeset --rewrite differs"; fi

if ! "$BIN/treetops" data/jet_limit_cycle.dat -o "$T/j" > "$T/log" 2>&1 || grep -q '^# incomplete' "$T/j.csv"; then
    fail jet_limit_cycle_runs "$(tail -2 "$T/log")"; exit 0
fi
pass jet_limit_cycle_runs

# Firings: both jets together, each on for exactly 2 rows (0.1 s), signs alternating.
check jet_limit_cycle_minimum_pulses '
    { if (a1 != a2) bad = bad " A1 != A2 at t=" t
      if (a1 != 0) { if (!on) { n++; if (n > 1 && a1 == last) bad = bad " same sign twice at t=" t; last = a1; start[n] = t; len = 0 } on = 1; len++ }
      else { if (on && len != 2) bad = bad " pulse of " len " rows at t=" start[n]; on = 0 } }
    END { if (bad == "" && n >= 4) printf "PASS %d pulses of 0.1 s, alternating\n", n; else printf "FAIL %d pulses:%s\n", n, bad }'

# Coast rates: exactly +-d_omega/2 = +-5e-4 rad/s whenever no jet fires (after the first pulse too).
check jet_limit_cycle_coast_rate '
    { if (a1 == 0 && !on) { d = (u < 0 ? -u : u) - 5e-4; if (d < 0) d = -d; if (d > m) m = d } on = (a1 != 0) }
    END { if (m < 1e-12) printf "PASS |H1.U1| = 5e-4 rad/s in every coast (dev %.1e)\n", m; else printf "FAIL coast rate deviates by %g\n", m }'

# Angle bounds: 0.009 - 3.4e-4 < max |theta| <= 0.0090375.
check jet_limit_cycle_angle_bounds '
    { a = q < 0 ? -q : q; if (a > m) m = a; if (q > hi) hi = q; if (q < lo) lo = q }
    END { if (m <= 0.0090375 + 1e-12 && hi > 0.009 - 3.4e-4 && -lo > 0.009 - 3.4e-4) printf "PASS theta between %.7f and %.7f rad\n", lo, hi
          else printf "FAIL theta between %.9g and %.9g, expected the peaks in (0.00866, 0.0090375]\n", lo, hi }'

# Period: mean interval between pulse starts = 36.2 s within 0.5 %.
check jet_limit_cycle_half_period '
    { if (a1 != 0 && !on) { n++; if (n == 1) f = t; l = t } on = (a1 != 0) }
    END { p = (l - f) / (n - 1); r = p / 36.2 - 1; if (r < 0) r = -r
          if (n >= 4 && r < 0.005) printf "PASS mean half-period %.3f s\n", p; else printf "FAIL mean half-period %g s over %d pulses\n", p, n }'

# Quantization: every S2 a multiple of q = 1e-4 rad/s, at least 5 levels seen.
check jet_limit_cycle_quantized '
    { k = s / 1e-4; r = k - int(k + (k < 0 ? -0.5 : 0.5)); if (r < 0) r = -r; if (r > m) m = r; lev[int(k + (k < 0 ? -0.5 : 0.5))] = 1 }
    END { for (x in lev) nl++; if (m < 1e-9 && nl >= 5) printf "PASS every S2 on a 1e-4 level (%d levels)\n", nl; else printf "FAIL off-level by %g steps, %d levels\n", m, nl }'

# Noise through the quantizer: in coasts at least 1 s after a pulse, the fraction of rows
# off the level +-5q is 2 (1 - Phi(q/(2 sigma))) = 0.0956, within 4 binomial standard errors.
check jet_limit_cycle_noise_fraction '
    { if (a1 != 0) last = t
      if (a1 == 0 && t - last >= 1 && last != "") { n++; if (s != (u > 0 ? 5e-4 : -5e-4) && s != (u > 0 ? 0.0005 : -0.0005)) k++ } }
    END { p = 0.09558070; se = sqrt(p * (1 - p) / n); f = k / n; d = f - p; if (d < 0) d = -d
          if (n > 1000 && d <= 4 * se) printf "PASS %.4f of %d coast rows off the level, expected 0.0956 +- %.4f\n", f, n, 4 * se
          else printf "FAIL %.4f of %d coast rows off the level, expected 0.0956 +- %.4f\n", f, n, 4 * se }'

# Lag at the start: |S2 - 5e-4 (1 - exp(-t/0.05))| <= q/2 + 4 sigma for t <= 0.3 s.
check jet_limit_cycle_lag '
    t <= 0.3 { d = s - 5e-4 * (1 - exp(-t / 0.05)); if (d < 0) d = -d; if (d > m) m = d }
    END { if (m <= 5e-5 + 1.2e-4) printf "PASS S2 follows the lag within %.2e rad/s\n", m; else printf "FAIL S2 off the lag by %g\n", m }'

# Energy: ENERGY(0) = 2.5e-5 J, ENERGY - WORK constant to 1e-9 of it.
check jet_limit_cycle_energy '
    { if (NR == 2) { e0 = e; d0 = e - w } d = e - w - d0; if (d < 0) d = -d; if (d > m) m = d }
    END { r = e0 / 2.5e-5 - 1; if (r < 0) r = -r; if (r < 1e-12 && m < 1e-9 * 2.5e-5) printf "PASS ENERGY(0) = 2.5e-5 J, ENERGY - WORK drift %.1e J\n", m
          else printf "FAIL ENERGY(0) %.17g, drift %g\n", e0, m }'

# The run's numbers quoted in manual/gallery-control.md, against this run.
PAGE=manual/gallery-control.md
flat=$(tr '\n' ' ' < "$PAGE" | tr -s ' ' | sed 's/−/-/g')
starts=$(awk -F, 'NR > 1 && $5 != 0 && p == 0 { printf "%s%.2f", n++ ? ", " : "", $1 } { p = $5 }' "$T/j.csv")
case "$flat" in
    *"at t = ${starts% *} and ${starts##* } s"*|*"at t = ${starts%, *} and ${starts##*, } s"*) pass "jet_limit_cycle_page_pulse_times ($starts)" ;;
    *) fail jet_limit_cycle_page_pulse_times "the run fires at $starts" ;;
esac
read -r lo hi < <(awk -F, 'NR > 1 { if ($2 > h) h = $2; if ($2 < l) l = $2 } END { printf "%.7f %.7f\n", l, h }' "$T/j.csv")
case "$flat" in *"between **$lo and $hi rad**"*) pass jet_limit_cycle_page_angle_range ;; *) fail jet_limit_cycle_page_angle_range "run: $lo to $hi" ;; esac
hp=$(awk -F, 'NR > 1 && $5 != 0 && p == 0 { n++; if (n == 1) f = $1; l = $1 } { p = $5 } END { printf "%.2f", (l - f) / (n - 1) }' "$T/j.csv")
case "$flat" in *"half-period is **$hp s**"*) pass jet_limit_cycle_page_half_period ;; *) fail jet_limit_cycle_page_half_period "run: $hp s" ;; esac
fr=$(awk -F, 'NR > 1 { if ($5 != 0) last = $1; if ($5 == 0 && last != "" && $1 - last >= 1) { n++; if ($4 != ($3 > 0 ? 0.0005 : -0.0005)) k++ } }
    END { printf "%.4f over %d rows", k / n, n }' "$T/j.csv")
case "$flat" in *"($fr, against 0.0956"*) pass jet_limit_cycle_page_noise_fraction ;; *) fail jet_limit_cycle_page_noise_fraction "run: $fr" ;; esac
lag=$(awk -F, 'NR > 1 && $1 + 0 <= 0.151 { printf "%s%g", n++ ? " " : "", $4 / 1e-4 }' "$T/j.csv")
hand=$(awk 'BEGIN { for (i = 0; i <= 3; ++i) { v = 5 * (1 - exp(-i)); printf "%s%d", i ? " " : "", int(v + 0.5) } }')
case "$flat" in *"0, then 3, 4 and 5·10⁻⁴ rad/s at t = 0.05, 0.1 and 0.15 s"*)
    if [ "$lag" = "0 3 4 5" ] && [ "$hand" = "0 3 4 5" ]; then pass "jet_limit_cycle_page_lag_levels (run $lag, hand $hand, x 1e-4)"
    else fail jet_limit_cycle_page_lag_levels "run $lag, hand $hand (x 1e-4 rad/s)"; fi ;;
    *) fail jet_limit_cycle_page_lag_levels "the page's lag sentence is not there" ;;
esac
# the angles at which the jets fire: 0.009025 (one sample past 0.009) and the early ones the page names
early=$(awk -F, 'NR > 1 && $5 != 0 && p == 0 { a = $2 < 0 ? -$2 : $2; s = sprintf("%.6g", a); if (s != "0.009025" && !(s in seen)) { seen[s] = 1; printf "%s%s", n++ ? " and " : "", s } } { p = $5 }' "$T/j.csv")
case "$flat" in *"(at |θ| = $early rad)"*) pass "jet_limit_cycle_page_early_firings ($early)" ;;
    *) fail jet_limit_cycle_page_early_firings "the run fires early at |theta| = $early" ;; esac
# ENERGY dips to almost 0 in each pulse (the rate passes through 0 halfway)
emin=$(awk -F, 'NR > 1 && !/^#/ { if (NR == 2 || $7 < m) m = $7 } END { printf "%.3g", m }' "$T/j.csv")
case "$flat" in *"it dips to almost 0 in each pulse"*)
    if awk -v e="$emin" 'BEGIN { exit !(e < 1e-3 * 2.5e-5) }'; then pass "jet_limit_cycle_page_energy_dip (min $emin J)"; else fail jet_limit_cycle_page_energy_dip "min ENERGY $emin J"; fi ;;
    *) fail jet_limit_cycle_page_energy_dip "not on the page" ;; esac
