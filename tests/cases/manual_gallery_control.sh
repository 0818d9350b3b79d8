#!/usr/bin/env bash
# The numbers of manual/gallery-control.md (control_samples.sh checks the decks'
# conservation laws and steady states; jet_limit_cycle.sh the jet deck):
#   attitude_control  H0 = I ω0 and |H0| = √48.2 by hand, |Ω| = |H0|/J; the PD
#                     loops' damping ratio and bandwidth from I θ̈ = −(KP θ + KD θ̇)
#                     (ζ = KD / (2√(KP I)), ωn = √(KP/I)); the run's saturation
#                     times and the decay of the rates
#   pointing_system   the MODE cards' frequencies; the gains 12J, 8J, 6J on the
#                     TF and CONNECT cards; the run's peak modal coordinate,
#                     overshoot, settling and carrier frequency
#   user_controller   the closed-loop poles: roots of 2s³ + 4s² + 8s + 4 (by
#                     Newton and deflation here); the run's overshoot and dip
# Numbers from the runs are compared rounded as on the page (or within the
# page's "about").
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
. tests/manual_lib.sh
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_gallery_control.XXXXXX")
trap 'rm -rf "$T"' EXIT
P=manual/gallery-control.md
run() { (cd data && "$BIN/treetops" "$1.dat" -o "$T/$1" > "$T/$1.log" 2>&1) || { fail "manual_gallery_control_$1_runs" "$(tail -1 "$T/$1.log")"; return 1; }; }
# first_time CSV NAME COND: first TIME at which the awk condition on v (the column) holds
first_time() { awk -F, -v c="$(col "$1" "$2")" "NR > 1 && !/^#/ { v = \$c; if ($3) { print \$1; exit } }" "$1"; }

# ---- attitude control ---------------------------------------------------------------------
quoted manual_gc_H0_x $P "(5, −3.6, 3.2) N·m·s" 5 "$(awk 'BEGIN { print 100 * 0.05 }')" 0
quoted manual_gc_H0_y $P "(5, −3.6, 3.2) N·m·s" -3.6 "$(awk 'BEGIN { print 120 * -0.03 }')" 1e-12
quoted manual_gc_H0_z $P "(5, −3.6, 3.2) N·m·s" 3.2 "$(awk 'BEGIN { print 80 * 0.04 }')" 1e-12
quoted manual_gc_H0_norm $P "|H0| = √48.2 = 6.9426 N·m·s" 6.9426 "$(awk 'BEGIN { printf "%.10g", sqrt(48.2) }')"
zeta=$(awk 'BEGIN { lo = 1; hi = 0; for (i = 1; i <= 3; ++i) { I = i == 1 ? 100 : i == 2 ? 120 : 80; z = 70 / (2 * sqrt(25 * I)); if (z < lo) lo = z; if (z > hi) hi = z } printf "%.3f %.3f", lo, hi }')
wn=$(awk 'BEGIN { printf "%.4g", sqrt(25 / 100) }')
if _flat < "$P" | grep -qF "The damping ratio is 0.6–0.8 and the bandwidth about 0.5 rad/s" && \
   awk -v z="$zeta" -v w="$wn" 'BEGIN { split(z, a, " "); exit !(a[1] >= 0.6 && a[2] <= 0.8 && w > 0.45 && w < 0.56) }'; then
    pass "manual_gc_pd_damping (ζ $zeta, ωn $wn rad/s at I = 100)"
else fail manual_gc_pd_damping "ζ from $zeta, ωn $wn"; fi
if run attitude_control; then
    c="$T/attitude_control.csv"
    om=$(awk -v a="$(stat "$c" A1.W last)" -v b="$(stat "$c" A2.W last)" -v d="$(stat "$c" A3.W last)" 'BEGIN { printf "%.8g", sqrt(a*a + b*b + d*d) }')
    quoted manual_gc_wheel_spin $P "(here |Ω| = 138.9 rad/s)" 138.9 "$om"
    quoted manual_gc_wheel_spin_hand $P "(here |Ω| = 138.9 rad/s)" 138.9 "$(awk 'BEGIN { printf "%.8g", sqrt(48.2) / 0.05 }')"
    # the body rates fall to zero in about 15 s: below 1 % of their start from there on
    t15=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) k[$i] = i; next } /^#/ { next }
        { w = sqrt($k["B1.WX"]^2 + $k["B1.WY"]^2 + $k["B1.WZ"]^2); if (NR == 2) w0 = w; if (w > 0.01 * w0) t = $1 } END { print t }' "$c")
    quoted manual_gc_rates_decay $P "The body rates fall to zero in about 15 s" 15 "$t15" 2.5
    # the saturation times, from the same deck printed every 0.01 s
    sed 's/^TIME    0.0         60.0        0.5$/TIME    0.0         60.0        0.01/' data/attitude_control.dat > "$T/fine.dat"
    if "$BIN/treetops" "$T/fine.dat" > /dev/null 2>&1; then
        f="$T/fine.csv"
        quoted manual_gc_A1_saturated $P "A1 stays at +2 N·m until t = 2.15 s" 2.15 "$(first_time "$f" A1 'v < 1.999999')"
        quoted manual_gc_A3_saturated $P "A3 until 0.83 s" 0.83 "$(first_time "$f" A3 'v < 1.999999')"
        quoted manual_gc_A2_saturated $P "A2 leaves −2 N·m after 0.23 s" 0.23 "$(first_time "$f" A2 'v > -1.999999')"
    else fail manual_gc_saturation_runs "the finely printed copy does not run"; fi
fi

# ---- pointing system --------------------------------------------------------------------------
f1=$(awk -F, '/^MODE,1,1,/ { print $4 }' data/pointing_system.dat)
f3=$(awk -F, '/^MODE,1,3,/ { print $4 }' data/pointing_system.dat)
quoted manual_gc_carrier_f1 $P "first bending at 6.04 Hz and second at 35.5 Hz" 6.04 "$f1"
quoted manual_gc_carrier_f3 $P "first bending at 6.04 Hz and second at 35.5 Hz" 35.5 "$f3"
quoted manual_gc_J_el $P "J_el = 0.6 + 10·0.1² = 0.7 kg·m²" 0.7 "$(awk 'BEGIN { print 0.6 + 10 * 0.01 }')" 1e-12
if grep -qE '^\+ +4\.8 +3\.2 +1\.0 +0\.0' data/pointing_system.dat && grep -qE '^CONNECT S2 +A1 +-2\.4' data/pointing_system.dat \
   && awk 'BEGIN { J = 0.4; d1 = 12*J - 4.8; d2 = 8*J - 3.2; d3 = 6*J - 2.4; exit !(d1*d1 + d2*d2 + d3*d3 < 1e-24) }'; then
    pass "manual_gc_pointing_gains (KP 12J = 4.8, KI 8J = 3.2, KD 6J = 2.4 at J_az = 0.4)"
else fail manual_gc_pointing_gains "the deck's azimuth gains are not 12J, 8J, 6J with J = 0.4"; fi
if run pointing_system; then
    c="$T/pointing_system.csv"
    em=$(awk -v a="$(stat "$c" E1.1 max)" -v b="$(stat "$c" E1.1 min)" -v d="$(stat "$c" E1.2 max)" -v e="$(stat "$c" E1.2 min)" \
        'BEGIN { m = a; if (-b > m) m = -b; if (d > m) m = d; if (-e > m) m = -e; printf "%.4g", m }')
    quoted manual_gc_modal_peak $P "the modal coordinates reach about 2.6·10⁻⁴" 2.6 "$(awk -v m="$em" 'BEGIN { print m * 1e4 }')" 0.1
    quoted manual_gc_overshoot $P "overshoot (H2.Q1 to 0.250 rad at t = 2 s)" 0.250 "$(stat "$c" H2.Q1 max)"
    quoted manual_gc_overshoot_time $P "overshoot (H2.Q1 to 0.250 rad at t = 2 s)" 2 "$(stat "$c" H2.Q1 argmax)" 0.1
    # settle in about 5 s: within 2 % of the steps (0.004 and 0.002 rad) from there on
    ts=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) k[$i] = i; next } /^#/ { next }
        { a = $k["H2.Q1"] - 0.2; b = $k["H2.Q2"] + 0.1; if (a < 0) a = -a; if (b < 0) b = -b; if (a > 0.004 || b > 0.002) t = $1 } END { print t }' "$c")
    quoted manual_gc_settle $P "and settle in about 5 s" 5 "$ts" 1
    quoted manual_gc_carrier_ringing $P "oscillate at about 3.2 Hz" 3.2 "$(freq "$c" E1.1 6)" 0.1
    res=$(awk -v a="$(stat "$c" H2.Q1 last)" -v b="$(stat "$c" H2.Q2 last)" 'BEGIN { a -= 0.2; b += 0.1; if (a < 0) a = -a; if (b < 0) b = -b; printf "%.3g", (a > b) ? a : b }')
    if _flat < "$P" | grep -qF "(about 3·10⁻⁶ in practice;" && awk -v r="$res" 'BEGIN { exit !(r > 3e-7 && r < 3e-5) }'; then
        pass "manual_gc_final_error (run $res)"
    else fail manual_gc_final_error "final pointing error $res, page about 3e-6"; fi
fi

# ---- user controller ------------------------------------------------------------------------------
read -r r1 re im < <(awk 'function p(s) { return ((2*s + 4)*s + 8)*s + 4 } function dp(s) { return (6*s + 8)*s + 8 }
    BEGIN { s = -0.5; for (i = 0; i < 100; ++i) s -= p(s) / dp(s)
        # deflate: 2s³ + 4s² + 8s + 4 = (s − r)(2s² + b s + c)
        b = 4 + 2*s; c = 8 + b*s; d = b*b - 8*c
        printf "%.6g %.6g %.6g\n", s, -b / 4, sqrt(-d) / 4 }')
quoted manual_gc_user_real_pole $P "with poles at −0.64 and −0.68 ± 1.63i" -0.64 "$r1"
quoted manual_gc_user_complex_re $P "with poles at −0.64 and −0.68 ± 1.63i" -0.68 "$re"
quoted manual_gc_user_complex_im $P "with poles at −0.64 and −0.68 ± 1.63i" 1.63 "$im"
if run user_controller; then
    c="$T/user_controller.csv"
    quoted manual_gc_user_overshoot $P "with an overshoot to 0.584 rad (at 2.3 s)" 0.584 "$(stat "$c" H1.Q1 max 0 10)"
    quoted manual_gc_user_overshoot_time $P "with an overshoot to 0.584 rad (at 2.3 s)" 2.3 "$(stat "$c" H1.Q1 argmax 0 10)"
    quoted manual_gc_user_dip $P "pushes it down to 0.277 rad" 0.277 "$(stat "$c" H1.Q1 min 10 40)"
fi
