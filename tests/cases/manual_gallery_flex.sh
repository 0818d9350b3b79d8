#!/usr/bin/env bash
# The numbers manual/gallery-flex.md quotes for the flexible sample decks,
# beyond the conservation laws of flex_samples.sh, against references computed
# here from formulas and from the decks' own cards:
#   flexible_arm            ENERGY(0) = ½K q0² + g Σ m z_cm; mean tip sag against
#                           the Euler–Bernoulli static deflection; out-of-plane
#                           frequency against the continuous cantilever carrying
#                           the rigid payload (root of its frequency determinant)
#   beam_on_hub             peak drive torque against I·α_max; deepest E2.1 against
#                           the quasi-static −α Σ m r φ / ω1² from the NODE/SHAPE cards
#   solar_array_spacecraft  antisymmetric bending on the free hub against
#                           f_c / √(1 − 2 L²/I_z) from the NODE/SHAPE cards
# The page's other numbers (MODE frequencies, runs' extremes and frequencies, hand
# sums over the NODE and SHAPE cards) are checked at the end, rounded as printed.
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
SIM=${TT_BIN:-$PWD/build}/treetops
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_gallery_flex.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
# near NAME VALUE REF RTOL
near() {
    if awk -v v="$2" -v r="$3" -v t="$4" 'BEGIN { e = (v - r) / r; if (e < 0) e = -e; exit !(e <= t) }'; then pass "$1"
    else fail "$1" "got $2, expected $3 within $4 relative"; fi
}
run() {
    if (cd data && "$SIM" "$1.dat" -o "$T/$1" > "$T/$1.log" 2>&1) && [ -s "$T/$1.csv" ]; then return 0; fi
    fail "manual_gallery_flex_$1_runs" "$(tail -2 "$T/$1.log")"; return 1
}
# col CSV NAME: column number of NAME
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
# freq CSV NAME TFROM: mean frequency of NAME from its upward crossings of its mean after TFROM
freq() {
    local c; c=$(col "$1" "$2")
    awk -F, -v c="$c" -v t0="$3" 'NR > 1 && !/^#/ && $1 > t0 { t[++n] = $1; v[n] = $c; s += $c }
        END { m = s / n; k = 0
              for (i = 2; i <= n; ++i) if (v[i-1] < m && v[i] >= m) {
                  x = t[i-1] + (m - v[i-1]) * (t[i] - t[i-1]) / (v[i] - v[i-1]); if (!k++) a = x; b = x }
              printf "%.10g\n", (k - 1) / (b - a) }' "$1"
}

# ---- flexible arm ------------------------------------------------------------
if run flexible_arm; then
    csv="$T/flexible_arm.csv"
    e0=$(awk -F, -v c="$(col "$csv" ENERGY)" 'NR == 2 { print $c }' "$csv")
    near manual_gallery_flex_arm_energy0 "$e0" "$(awk 'BEGIN { printf "%.12g", 0.5*400*0.25 + 9.81*(8*0.1 + 3.6*0.2 + 2*0.2) }')" 1e-9
    sag=$(awk -F, -v c="$(col "$csv" N2.7.Z)" 'NR > 1 && !/^#/ { s += $c; n++ } END { printf "%.10g", 0.2 - s / n }' "$csv")
    ref=$(awk 'BEGIN { EI = 2000; L = 1.2; q = 3*9.81; P = 2*9.81
        printf "%.10g", q*L^4/(8*EI) + P*L^3/(3*EI) + 0.05*P*L^2/(2*EI) }')
    near manual_gallery_flex_arm_static_sag "$sag" "$ref" 0.02
    f=$(freq "$csv" N2.7.Z 1)
    # Continuous cantilever (EI, m, L) with a rigid tip body (mass M, CM offset e, inertia Jc about the CM):
    # w = A(cos − cosh) + B(sin − sinh); at x = L: EI w‴ = −Mω²(w + e w′), EI w″ = Jc ω² w′ + e M ω² (w + e w′).
    ref=$(awk 'function d(w,   b, x, W0, W1, W2, W3, V0, V1, V2, V3, r1a, r1b, r2a, r2b) {
            b = (m*w*w/EI)^0.25; x = b*L
            W0 = cos(x) - ch(x); V0 = sin(x) - sh(x)
            W1 = b*(-sin(x) - sh(x)); V1 = b*(cos(x) - ch(x))
            W2 = b*b*(-cos(x) - ch(x)); V2 = b*b*(-sin(x) - sh(x))
            W3 = b^3*(sin(x) - sh(x)); V3 = b^3*(-cos(x) - ch(x))
            r1a = EI*W3 + M*w*w*(W0 + e*W1); r1b = EI*V3 + M*w*w*(V0 + e*V1)
            r2a = EI*W2 - Jc*w*w*W1 - e*M*w*w*(W0 + e*W1); r2b = EI*V2 - Jc*w*w*V1 - e*M*w*w*(V0 + e*V1)
            return r1a*r2b - r1b*r2a }
        function ch(x) { return (exp(x) + exp(-x))/2 } function sh(x) { return (exp(x) - exp(-x))/2 }
        BEGIN { EI = 2000; m = 3; L = 1.2; M = 2; e = 0.05; Jc = 0.006
            for (w = 1; d(w)*d(w + 0.5) > 0; w += 0.5);
            lo = w; hi = w + 0.5; for (i = 0; i < 100; ++i) { mid = (lo + hi)/2; if (d(lo)*d(mid) <= 0) hi = mid; else lo = mid }
            printf "%.10g", lo/(2*3.141592653589793) }')
    near manual_gallery_flex_arm_out_of_plane_frequency "$f" "$ref" 0.01
    near manual_gallery_flex_arm_payload_frequency_ref "$ref" 5.311 1e-3
fi

# ---- beam on hub ---------------------------------------------------------------
if run beam_on_hub; then
    csv="$T/beam_on_hub.csv"
    fmax=$(awk -F, -v c="$(col "$csv" H1.F1)" 'NR > 1 && !/^#/ && (n++ == 0 || $c > m) { m = $c } END { printf "%.10g", m }' "$csv")
    # I = I_hub + Σ m x² = 2.5 + 7.78125; α_max of CYCLOID (DURATION 3, AMP 2) = 2·2/3.
    near manual_gallery_flex_hub_peak_torque "$fmax" "$(awk 'BEGIN { printf "%.10g", (2.5 + 7.78125) * 4/3 }')" 0.01
    emin=$(awk -F, -v c="$(col "$csv" E2.1)" 'NR > 1 && !/^#/ && (n++ == 0 || $c < m) { m = $c } END { printf "%.10g", m }' "$csv")
    # Σ m_n (0.5 + x_n) φ_1n,y from the deck's NODE and mode-1 SHAPE cards of body 2.
    ref=$(awk -F'[, ]+' '/^NODE/ && $2 == 2 { x[$3] = $4; mass[$3] = $7 }
        /^SHAPE/ && $2 == 2 && $3 == 1 { phy[$4] = $6 }
        /^MODE/ && $2 == 2 && $3 == 1 { f = $4 }
        END { for (n in x) s += mass[n] * (0.5 + x[n]) * phy[n]; w = 2*3.141592653589793*f; printf "%.10g", -s * (4/3) / (w*w) }' data/beam_on_hub.dat)
    near manual_gallery_flex_hub_quasi_static_bending "$emin" "$ref" 0.02
fi

# ---- spacecraft with two solar arrays -------------------------------------------
if run solar_array_spacecraft; then
    csv="$T/solar_array_spacecraft.csv"
    f=$(freq "$csv" E2.1 0)
    ref=$(awk -F',' '/^NODE,2,/ { n = $3; y[n] = $5; mass[n] = $7; getline; jzz[n] = $4 }
        /^SHAPE,2,1,/ { n = $4; px[n] = $5; getline; rz[n] = $4 }
        /^MODE,2,1,/ { fc = $4 }
        END { I = 90; for (n in y) { r = 0.8 + y[n]; I += 2 * (mass[n]*r*r + jzz[n]); L += -mass[n]*r*px[n] + jzz[n]*rz[n] }
              printf "%.10g", fc / sqrt(1 - 2*L*L/I) }' data/solar_array_spacecraft.dat)
    near manual_gallery_flex_arrays_free_hub_frequency "$f" "$ref" 0.005
fi

# ---- the other numbers of the page, rounded as printed ------------------------------
# MODE cards' frequencies; the runs' extremes, frequencies and first rows; the
# hand formulas the page gives (rigid base frequency, point-mass tip frequency,
# coupling sums from the NODE and SHAPE cards); "about … in practice" drifts
# within a factor 10.
. tests/manual_lib.sh
P=manual/gallery-flex.md
mode() { awk -F, -v b="$2" -v m="$3" '$1 == "MODE" && $2 == b && $3 == m { print $4 }' "data/$1.dat"; }
order() {
    if ! _flat < "$P" | grep -qF -- "$(printf '%s' "$2" | _flat)"; then fail "$1" "not on $P: \"$2\""; return; fi
    if awk -v g="$4" -v n="$3" 'BEGIN { exit !(g + 0 <= 10 * n && g + 0 >= n / 10) }'; then pass "$1 ($3, run $4)"
    else fail "$1" "page says about $3, run gives $4"; fi
}
ewdrift() { awk -F, -v a="$(col "$1" ENERGY)" -v b="$(col "$1" WORK)" 'NR > 1 && !/^#/ { e = $a - $b; if (NR == 2) e0 = e; d = e - e0; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }' "$1"; }

quoted manual_gallery_flex_arm_f1 $P "9.907 Hz (E2.1 in the horizontal" 9.907 "$(mode flexible_arm 2 1)"
quoted manual_gallery_flex_arm_f3 $P "and 60.24 Hz (E2.3, E2.4)" 60.24 "$(mode flexible_arm 2 3)"
quoted manual_gallery_flex_arm_energy0_page $P "so ENERGY(0) = 68.8352 J" 68.8352 "$(awk 'BEGIN { printf "%.10g", 0.5*400*0.25 + 9.81*(8*0.1 + 3.6*0.2 + 2*0.2) }')"
quoted manual_gallery_flex_arm_gravity0 $P "2·0.2) = 18.8352 J" 18.8352 "$(awk 'BEGIN { printf "%.10g", 9.81*(8*0.1 + 3.6*0.2 + 2*0.2) }')"
sag=$(awk 'BEGIN { EI = 2000; L = 1.2; q = 3*9.81; P = 2*9.81; printf "%.10g", 1000 * (q*L^4/(8*EI) + P*L^3/(3*EI) + 0.05*P*L^2/(2*EI)) }')
quoted manual_gallery_flex_arm_sag_formula $P "(0.05 P)L²/(2EI) = 9.82 mm" 9.82 "$sag"
quoted manual_gallery_flex_arm_twice $P "twice 9.84 mm" 9.84 "$(awk -v s="$sag" 'BEGIN { print s }')" 0.03
# point mass at the tip: the frequency equation of a cantilever with a tip mass M,
# 1 + cos βL cosh βL + (M/mL) βL (cos βL sinh βL − sin βL cosh βL) = 0 (Blevins Table 8-1)
pm=$(awk 'function ch(x) { return (exp(x) + exp(-x))/2 } function sh(x) { return (exp(x) - exp(-x))/2 }
    function g(b) { return 1 + cos(b)*ch(b) + r*b*(cos(b)*sh(b) - sin(b)*ch(b)) }
    BEGIN { r = 2 / (3 * 1.2); lo = 0.3; hi = 1.8; for (i = 0; i < 200; ++i) { m = (lo + hi)/2; if (g(lo)*g(m) <= 0) hi = m; else lo = m }
            b = lo / 1.2; printf "%.10g", b*b*sqrt(2000/3) / (2*3.141592653589793) }')
quoted manual_gallery_flex_arm_point_mass $P "it would be 5.549 Hz" 5.549 "$pm"
# NODE cards of body 2 in either form (fixed-format fields split at blanks: these have none blank)
read -r Irig fr Ilump < <(awk '/^NODE/ { if (index($0, ",")) n = split($0, f, ","); else n = split($0, f, " ")
        if (f[2] == 2) { x = f[4] + 0; s += f[7] * x * x } }
    END { I = 0.05 + s + 2*1.25^2 + 0.006; printf "%.10g %.10g %.10g\n", I, sqrt(400/I)/(2*3.141592653589793), s }' data/flexible_arm.dat)
quoted manual_gallery_flex_arm_rigid_inertia $P "4.933 kg·m² about the axis" 4.933 "$Irig"
quoted manual_gallery_flex_arm_lumped $P "(the link's lumped nodes give 1.752)" 1.752 "$Ilump"
quoted manual_gallery_flex_arm_rigid_freq $P "√(400/I)/2π = 1.433 Hz" 1.433 "$fr"
if run flexible_arm; then
    c="$T/flexible_arm.csv"
    fb=$(freq "$c" H1.Q1 0)
    quoted manual_gallery_flex_arm_base_freq $P "swings back and forth about 0 at 1.384 Hz" 1.384 "$fb"
    quoted manual_gallery_flex_arm_base_lower $P "The run's 1.384 Hz is 3.4 % lower" 3.4 "$(awk -v a="$fb" -v b="$fr" 'BEGIN { print 100 * (1 - a / b) }')"
    # the last full swing: its peak between 3.4 and 3.9 s
    quoted manual_gallery_flex_arm_swing_end $P "the swing falls from 0.5 to 0.18 rad in 4 s" 0.18 \
        "$(awk -v a="$(stat "$c" H1.Q1 max 3.4 3.9)" -v b="$(stat "$c" H1.Q1 min 3.4 3.9)" 'BEGIN { if (-b > a) a = -b; print a }')"
    quoted manual_gallery_flex_arm_work $P "WORK ends at −44.32 J" -44.32 "$(stat "$c" WORK last)"
    quoted manual_gallery_flex_arm_tip_low $P "between its undeformed height 0.2 m and 0.1803 m at 5.30 Hz" 0.1803 "$(stat "$c" N2.7.Z min)"
    f=$(freq "$c" N2.7.Z 1)
    quoted manual_gallery_flex_arm_tip_freq $P "and 0.1803 m at 5.30 Hz" 5.30 "$f"
    quoted manual_gallery_flex_arm_tip_freq_run $P "run's N2.7.Z oscillates at 5.298 Hz" 5.298 "$f"
    quoted manual_gallery_flex_arm_tip_lower $P "after t = 1 s), 0.24 % lower" 0.24 "$(awk -v f="$f" 'BEGIN { print 100 * (1 - f / 5.311) }')"
    quoted manual_gallery_flex_arm_mean_sag $P "puts the sag at 9.74 mm" 9.74 "$(awk -v m="$(stat "$c" N2.7.Z mean)" 'BEGIN { print 1000 * (0.2 - m) }')"
    quoted manual_gallery_flex_arm_lowest $P "its lowest point 19.68 mm below the clamp" 19.68 "$(awk -v m="$(stat "$c" N2.7.Z min)" 'BEGIN { print 1000 * (0.2 - m) }')"
    order manual_gallery_flex_arm_ew_drift "(about 2e-11 J in practice)" 2e-11 "$(ewdrift "$c")"
fi

quoted manual_gallery_flex_hub_f1 $P "Its three modes: 3.586 Hz in the plane" 3.586 "$(mode beam_on_hub 2 1)"
quoted manual_gallery_flex_hub_f2 $P "7.173 Hz out of it (E2.2, EIy)" 7.173 "$(mode beam_on_hub 2 2)"
quoted manual_gallery_flex_hub_f3 $P "and 22.09 Hz, the second in-plane mode" 22.09 "$(mode beam_on_hub 2 3)"
quoted manual_gallery_flex_hub_w1 $P "(2 rad/s against 22.5 rad/s)" 22.5 "$(awk -v f="$(mode beam_on_hub 2 1)" 'BEGIN { print 2 * 3.141592653589793 * f }')"
quoted manual_gallery_flex_hub_rigid_torque $P "a rigid system would need 13.708 N·m" 13.708 "$(awk 'BEGIN { print (2.5 + 7.78125) * 4/3 }')"
quoted manual_gallery_flex_hub_HZ $P "so HZ = 2 · 10.28125 = 20.5625 N·m·s" 20.5625 "$(awk 'BEGIN { print 2 * (2.5 + 7.78125) }')"
s=$(awk -F'[, ]+' '/^NODE/ && $2 == 2 { x[$3] = $4; mass[$3] = $7 } /^SHAPE/ && $2 == 2 && $3 == 1 { phy[$4] = $6 }
    END { for (n in x) s += mass[n] * (0.5 + x[n]) * phy[n]; printf "%.10g", s }' data/beam_on_hub.dat)
quoted manual_gallery_flex_hub_sum $P "the sum is 2.65361 kg·m" 2.65361 "$s"
quoted manual_gallery_flex_hub_quasi_static $P "): −0.00697 at α = 4/3" -0.00697 \
    "$(awk -v s="$s" -v f="$(mode beam_on_hub 2 1)" 'BEGIN { w = 2*3.141592653589793*f; print -s * (4/3) / (w*w) }')"
if run beam_on_hub; then
    c="$T/beam_on_hub.csv"
    quoted manual_gallery_flex_hub_HZ_run $P "The run ends at 20.5618" 20.5618 "$(stat "$c" HZ last)"
    quoted manual_gallery_flex_hub_peak_torque_run $P "H1.F1 peaks at 13.733 N·m at t = 1.98 s" 13.733 "$(stat "$c" H1.F1 max)"
    quoted manual_gallery_flex_hub_peak_torque_time $P "H1.F1 peaks at 13.733 N·m at t = 1.98 s" 1.98 "$(stat "$c" H1.F1 argmax)"
    quoted manual_gallery_flex_hub_min_bending $P "The run's minimum is −0.00700 at t = 1.97 s" -0.00700 "$(stat "$c" E2.1 min)"
    quoted manual_gallery_flex_hub_min_bending_time $P "The run's minimum is −0.00700 at t = 1.97 s" 1.97 "$(stat "$c" E2.1 argmin)"
    e3=$(awk -v a="$(stat "$c" E2.3 max)" -v b="$(stat "$c" E2.3 min)" 'BEGIN { if (-b > a) a = -b; print a }')
    if _flat < "$P" | grep -qF "(|E2.3| < 5·10⁻⁵)" && awk -v e="$e3" 'BEGIN { exit !(e < 5e-5) }'; then pass "manual_gallery_flex_hub_second_mode (max |E2.3| $e3)"
    else fail manual_gallery_flex_hub_second_mode "max |E2.3| = $e3"; fi
fi

quoted manual_gallery_flex_arrays_f1 $P "0.4938 Hz, bending out of the array plane" 0.4938 "$(mode solar_array_spacecraft 2 1)"
quoted manual_gallery_flex_arrays_f2 $P "1.374 Hz, torsion" 1.374 "$(mode solar_array_spacecraft 2 2)"
quoted manual_gallery_flex_arrays_f3 $P "1.931 Hz, bending in the plane" 1.931 "$(mode solar_array_spacecraft 2 3)"
quoted manual_gallery_flex_arrays_fc $P "where f_c = 0.4937654 Hz is the" 0.4937654 "$(mode solar_array_spacecraft 2 1)"
read -r L Iz fref < <(awk -F',' '/^NODE,2,/ { n = $3; y[n] = $5; mass[n] = $7; getline; jzz[n] = $4 }
    /^SHAPE,2,1,/ { n = $4; px[n] = $5; getline; rz[n] = $4 } /^MODE,2,1,/ { fc = $4 }
    END { I = 90; for (n in y) { r = 0.8 + y[n]; I += 2 * (mass[n]*r*r + jzz[n]); L += -mass[n]*r*px[n] + jzz[n]*rz[n] }
          printf "%.10g %.10g %.10g\n", L, I, fc / sqrt(1 - 2*L*L/I) }' data/solar_array_spacecraft.dat)
quoted manual_gallery_flex_arrays_L $P "−11.024 kg·m the coupling" -11.024 "$L"
quoted manual_gallery_flex_arrays_Iz $P "= 351.98 kg·m² the whole spacecraft's inertia" 351.98 "$Iz"
quoted manual_gallery_flex_arrays_fref $P "This gives 0.8876 Hz" 0.8876 "$fref"
if run solar_array_spacecraft; then
    c="$T/solar_array_spacecraft.csv"
    quoted manual_gallery_flex_arrays_f_run $P "the zero crossings of E2.1 give 0.8875 Hz" 0.8875 "$(freq "$c" E2.1 0)"
    quoted manual_gallery_flex_arrays_f_run2 $P "arrays' 0.4938 Hz but 0.8875 Hz" 0.8875 "$(freq "$c" E2.1 0)"
    quoted manual_gallery_flex_arrays_torsion $P "its own frequency, 1.42 Hz" 1.42 "$(freq "$c" E2.2 0)"
    quoted manual_gallery_flex_arrays_wz_min $P "B1.WZ oscillates between 0.020 and 0.077 rad/s" 0.020 "$(stat "$c" B1.WZ min)"
    quoted manual_gallery_flex_arrays_wz_max $P "B1.WZ oscillates between 0.020 and 0.077 rad/s" 0.077 "$(stat "$c" B1.WZ max)"
    quoted manual_gallery_flex_arrays_energy $P "ENERGY = 0.6031804 J" 0.6031804 "$(stat "$c" ENERGY first)"
    i=0; for v in 7.479808 -0.5185258 17.60271; do i=$((i + 1)); n=$(echo HX HY HZ | cut -d' ' -f$i)
        quoted "manual_gallery_flex_arrays_$n" $P "H = (7.479808, −0.5185258, 17.60271) N·m·s" "$v" "$(stat "$c" "$n" first)"; done
    i=0; for v in 2.16 -0.08 -0.9790327; do i=$((i + 1)); n=$(echo PX PY PZ | cut -d' ' -f$i)
        quoted "manual_gallery_flex_arrays_$n" $P "P = (2.16, −0.08, −0.9790327) N·s" "$v" "$(stat "$c" "$n" first)"; done
fi
