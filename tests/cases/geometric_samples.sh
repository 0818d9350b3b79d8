#!/usr/bin/env bash
# The geometric-stiffness sample decks (manual/geometric-stiffness.md):
#   spinup_beam.dat               spun up to 1.6 x the first bending frequency: runs,
#                                 the tip lag stays below 0.5 m (quasi-static estimate
#                                 for the peak angular acceleration 0.4 rad/s^2:
#                                 11/120 q0 L^4/EI = 0.31 m with q0 = m a L), the hub
#                                 ends at 6 rad/s, ENERGY - WORK constant
#   spinup_beam_conventional.dat  the same without geometric stiffness: exit 1 when
#                                 the deflection passes the beam's length
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
SIM=${TT_BIN:-$PWD/build}/treetops
T=$(mktemp -d "${TMPDIR:-/tmp}/geometric_samples.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }

cp data/spinup_beam.dat data/spinup_beam_conventional.dat "$T/"
(cd "$T" && "$SIM" spinup_beam.dat -o stiff > stiff.log 2>&1)
rc=$?
if [ $rc -eq 0 ] && ! grep -q '^# incomplete' "$T/stiff.csv"; then
    pass geometric_sample_spinup_runs
    read -r peak drift big last < <(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
        { s = $(c["S1"]); if (s < 0) s = -s; if (s > p) p = s
          e = $(c["ENERGY"]) - $(c["WORK"]); if (NR == 2) e0 = e; d = e - e0; if (d < 0) d = -d; if (d > m) m = d
          if ($(c["ENERGY"]) > b) b = $(c["ENERGY"]); u = $(c["H1.U1"]) }
        END { printf "%.17g %.17g %.17g %.17g\n", p, m, b, u }' "$T/stiff.csv")
    if awk -v p="$peak" 'BEGIN { exit !(p > 0.1 && p < 0.5) }'; then pass geometric_sample_spinup_tip_bounded
    else fail geometric_sample_spinup_tip_bounded "peak tip deflection $peak m, expected 0.1 to 0.5"; fi
    if awk -v d="$drift" -v b="$big" 'BEGIN { exit !(d <= 1e-7 * b) }'; then pass geometric_sample_spinup_energy_minus_work
    else fail geometric_sample_spinup_energy_minus_work "ENERGY - WORK varies by $drift (ENERGY up to $big)"; fi
    if awk -v u="$last" 'BEGIN { e = u - 6; exit !(e < 1e-12 && e > -1e-12) }'; then pass geometric_sample_spinup_final_rate
    else fail geometric_sample_spinup_final_rate "H1.U1 ends at $last, expected 6"; fi
else
    fail geometric_sample_spinup_runs "treetops exit $rc: $(tail -2 "$T/stiff.log")"
fi

(cd "$T" && "$SIM" spinup_beam_conventional.dat -o conv > conv.log 2>&1)
rc=$?
if [ $rc -eq 1 ] && grep -q "^# incomplete: .*elastic deflection .* exceeds the body's size 10 m" "$T/conv.csv"; then
    pass geometric_sample_conventional_diverges
else
    fail geometric_sample_conventional_diverges "exit $rc, last line: $(tail -1 "$T/conv.csv" 2>/dev/null)"
fi

# ---- the numbers manual/geometric-stiffness.md quotes for the two runs ----------------
. tests/manual_lib.sh
P=manual/geometric-stiffness.md
if [ -s "$T/stiff.csv" ]; then
    quoted geometric_sample_page_peak $P "the tip lags by up to 0.28 m (S1 peaks at t = 13.6 s" 0.28 "$(awk -v a="$(stat "$T/stiff.csv" S1 max)" -v b="$(stat "$T/stiff.csv" S1 min)" 'BEGIN { if (-b > a) a = -b; print a }')"
    tp=$(awk -F, -v c="$(col "$T/stiff.csv" S1)" 'NR > 1 && !/^#/ { s = $c < 0 ? -$c : $c; if (s > m) { m = s; t = $1 } } END { print t }' "$T/stiff.csv")
    quoted geometric_sample_page_peak_time $P "(S1 peaks at t = 13.6 s" 13.6 "$tp"
fi
# quasi-static 11/120 q0 L^4/EI, q0 = m α L; the CYCLOID rate AMP (s − sin 2πs / 2π) has the
# angular acceleration (AMP/DURATION)(1 − cos 2πs), at most 2 AMP/DURATION = 0.4 rad/s²
quoted geometric_sample_page_quasi_static $P "α = 0.4 rad/s² is 0.31 m" 0.31 "$(awk 'BEGIN { print 11/120 * 1.2 * 0.4 * 10 * 1e4 / 1.4e4 }')"
quoted geometric_sample_page_alpha $P "α = 0.4 rad/s² is 0.31 m" 0.4 "$(awk 'BEGIN { print 2 * 6 / 30 }')"
# ω1 of the continuous cantilever: (1.875104…)² √(EI/(m L⁴)) (Blevins Table 8-1)
quoted geometric_sample_page_w1 $P "once the rate passes ω1 = 3.80 rad/s" 3.80 "$(awk 'BEGIN { print 1.875104068711961^2 * sqrt(1.4e4 / (1.2 * 1e4)) }')"
if [ -s "$T/conv.csv" ]; then
    tw=$(awk -F, -v c="$(col "$T/conv.csv" H1.U1)" 'NR > 1 && !/^#/ && $c >= 3.7977 { print $1; exit }' "$T/conv.csv")
    quoted geometric_sample_page_passes_w1 $P "(at t = 17.05 s)" 17.05 "$tw" 0.05
    stop=$(sed -n 's/^# incomplete: t=\([0-9.]*\):.*/\1/p' "$T/conv.csv")
    quoted geometric_sample_page_stop $P "the run stops (exit 1) at t = 17.98 s" 17.98 "$stop"
    defl=$(sed -n 's/^# incomplete:.*elastic deflection \([0-9.]*\) m.*/\1/p' "$T/conv.csv")
    quoted geometric_sample_page_stop_deflection $P "when the tip deflection (10.04 m) exceeds" 10.04 "$defl" 0
fi
