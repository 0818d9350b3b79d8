#!/usr/bin/env bash
# The numbers of manual/gallery.md. samples.sh checks each deck against its
# reference (formula, textbook, conservation law); this script checks that the
# page quotes those references and the runs' results as they are:
#   references recomputed here from the formulas the page names: the exact
#   pendulum period 4 K(k)/√(g/l) (K by the AGM, Abramowitz & Stegun 17.6), the
#   double pendulum's potential V0, the top's tilt and Goldstein §5.7 precession
#   roots, the coupled pendulums' normal modes (Marion & Thornton §12.2);
#   the runs' numbers (first rows, extremes, crossing times, final angles)
#   from the decks' .csv, rounded as on the page; "about … in practice" sizes
#   of rounding-level drifts within a factor 10.
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
. tests/manual_lib.sh
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_gallery.XXXXXX")
trap 'rm -rf "$T"' EXIT
P=manual/gallery.md
# order ID PHRASE NUM GOT: PHRASE on the page, GOT within a factor 10 of NUM
order() {
    if ! _flat < "$P" | grep -qF -- "$(printf '%s' "$2" | _flat)"; then fail "$1" "not on $P: \"$2\""; return; fi
    if awk -v g="$4" -v n="$3" 'BEGIN { exit !(g + 0 <= 10 * n && g + 0 >= n / 10) }'; then pass "$1 ($3, run $4)"
    else fail "$1" "page says about $3, run gives $4"; fi
}
# spread CSV NAME: max − min of the column
spread() { awk -v a="$(stat "$1" "$2" max)" -v b="$(stat "$1" "$2" min)" 'BEGIN { printf "%.6g", a - b }'; }
run() { "$BIN/treetops" "data/$1.dat" -o "$T/$1" > "$T/$1.log" 2>&1 || { fail "manual_gallery_$1_runs" "$(tail -1 "$T/$1.log")"; return 1; }; }

# ---- pendulum ----------------------------------------------------------------------
period=$(awk 'function agm(a, b) { while (a - b > 1e-16 * a || b - a > 1e-16 * a) { c = (a + b) / 2; b = sqrt(a * b); a = c } return a }
    BEGIN { k = sin(0.25); K = 3.141592653589793 / (2 * agm(1, sqrt(1 - k * k))); printf "%.12g", 4 * K / sqrt(9.81) }')
quoted manual_gallery_pendulum_period $P "this gives T = 2.037867915 s" 2.037867915 "$period"
quoted manual_gallery_pendulum_small_angle $P "2π√(l/g) = 2.006067 s is 1.6 % shorter" 2.006067 "$(awk 'BEGIN { printf "%.12g", 2 * 3.141592653589793 / sqrt(9.81) }')"
quoted manual_gallery_pendulum_shorter $P "2π√(l/g) = 2.006067 s is 1.6 % shorter" 1.6 "$(awk -v T="$period" 'BEGIN { printf "%.6g", 100 * (1 - 2 * 3.141592653589793 / sqrt(9.81) / T) }')"
quoted manual_gallery_pendulum_energy $P "ENERGY = −m g l cos θ0 = −8.609084932 J" -8.609084932 "$(awk 'BEGIN { printf "%.12g", -9.81 * cos(0.5) }')"
if run pendulum; then
    quoted manual_gallery_pendulum_energy_run $P "ENERGY = −m g l cos θ0 = −8.609084932 J" -8.609084932 "$(stat "$T/pendulum.csv" ENERGY first)"
    # 7 periods: turning points (sign changes of H1.U1 after t = 0) two apart
    n=$(awk -F, 'NR > 2 && !/^#/ { if ((p < 0) != ($3 < 0) && $3 != 0 && p != 0) k++ } NR > 1 { p = $3 } END { print k - 2 }' "$T/pendulum.csv")
    quoted manual_gallery_pendulum_periods $P "two apart: 7 periods" 7 "$n" 0
fi

# ---- double pendulum ----------------------------------------------------------------------
V0=$(awk 'BEGIN { g = 9.81; m = 1; L = 0.6; printf "%.14g", -m*g*(L/2)*cos(1.5) - m*g*(L*cos(1.5) + (L/2)*cos(2.5)) }')
quoted manual_gallery_double_V0 $P "cos(q1 + q2)) = 1.73322690703 J" 1.73322690703 "$V0"
if run double_pendulum; then
    c="$T/double_pendulum.csv"
    quoted manual_gallery_double_V0_run $P "cos(q1 + q2)) = 1.73322690703 J" 1.73322690703 "$(stat "$c" ENERGY first)"
    # both angles within ±2.01 rad until the first row beyond
    t2=$(awk -F, 'NR > 1 && !/^#/ { a = $2 < 0 ? -$2 : $2; b = $3 < 0 ? -$3 : $3; if (a > 2.01 || b > 2.01) { print $1; exit } }' "$c")
    quoted manual_gallery_double_within_2 $P "Both angles swing within ±2.01 rad until t = 8.97 s" 8.97 "$t2" 0.001
    tpi=$(awk -F, 'NR > 2 && !/^#/ && p > -3.141592653589793 && $3 <= -3.141592653589793 { printf "%.6g", pt + (-3.141592653589793 - p) * ($1 - pt) / ($3 - p); exit } NR > 1 { pt = $1; p = $3 }' "$c")
    quoted manual_gallery_double_over_the_top $P "H2.Q1 passes −π at t = 9.38 s" 9.38 "$tpi"
    quoted manual_gallery_double_final $P "reaches −8.75 rad at the end" -8.75 "$(stat "$c" H2.Q1 last)"
    order manual_gallery_double_energy_drift "about 5e-11 in practice" 5e-11 "$(awk -v s="$(spread "$c" ENERGY)" -v v="$V0" 'BEGIN { printf "%.3g", s / v }')"
fi

# ---- heavy symmetric top ---------------------------------------------------------------------
read -r th deg I1 slow fast gyro prec wy < <(awk 'BEGIN { c = 0.96^2 - 0.28^2; s = 2*0.96*0.28; th = atan2(s, c); I1 = 0.0012 + 0.01
    a = I1 * c; b = -0.002 * 150; cc = 9.81 * 0.1; d = sqrt(b*b - 4*a*cc)
    printf "%.12g %.12g %.12g %.12g %.12g %.12g %.12g %.12g\n", th, th * 180 / 3.141592653589793, I1, (-b - d) / (2*a), (-b + d) / (2*a), cc / (0.002 * 150),
        2 * 3.141592653589793 / ((-b - d) / (2*a)), (-b - d) / (2*a) * s }')
quoted manual_gallery_top_tilt $P "= 0.5675882184 rad (32.52°)" 0.5675882184 "$th"
quoted manual_gallery_top_tilt_deg $P "= 0.5675882184 rad (32.52°)" 32.52 "$deg"
quoted manual_gallery_top_cos $P "cos θ = 0.96² − 0.28² = 0.8432" 0.8432 "$(awk 'BEGIN { print 0.96^2 - 0.28^2 }')"
quoted manual_gallery_top_I1 $P "I1 = 0.0012 + M l² = 0.0112 kg·m²" 0.0112 "$I1"
quoted manual_gallery_top_slow_root $P "Its slow root is φ̇ = 3.701243654 rad/s" 3.701243654 "$slow"
quoted manual_gallery_top_period $P "a precession period of 1.6976 s" 1.6976 "$prec"
quoted manual_gallery_top_fast_root $P "The fast root, 28.07 rad/s" 28.07 "$fast"
quoted manual_gallery_top_gyroscopic $P "M g l / (I3 ω3) = 3.27 rad/s" 3.27 "$gyro"
quoted manual_gallery_top_rate_y $P "(0, φ̇ sin θ, ω3) = (0, 1.9897885885, 150) rad/s" 1.9897885885 "$wy"
if run spinning_top; then
    c="$T/spinning_top.csv"
    read -r az dt < <(awk -F, -v th="$th" 'NR == 1 { for (i = 1; i <= NF; ++i) k[$i] = i; next } /^#/ { next }
        { e0 = $k["B1.E0"]; e1 = $k["B1.E1"]; e2 = $k["B1.E2"]; e3 = $k["B1.E3"]
          x = 2 * (e1 * e3 + e0 * e2); y = 2 * (e2 * e3 - e0 * e1); z = e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3
          t = atan2(sqrt(x * x + y * y), z) - th; if (t < 0) t = -t; if (t > m) m = t
          a = atan2(x, -y); if (n++) { while (a - last > 3.141592653589793) a -= 6.283185307179586; while (a - last < -3.141592653589793) a += 6.283185307179586 }
          last = a } END { printf "%.8g %.3g\n", last, m }' "$c")
    quoted manual_gallery_top_azimuth_end $P "the azimuth a straight line reaching 11.10 rad at t = 3 s" 11.10 "$az"
    quoted manual_gallery_top_tilt_line $P "the tilt is a flat line at 0.5676 rad" 0.5676 "$th"
    order manual_gallery_top_tilt_dev "(about 1e-10 in practice)" 1e-10 "$dt"
fi

# ---- spacecraft with two booms ------------------------------------------------------------------
quoted manual_gallery_spacecraft_spring_energy $P "½ Σ K q² = 25.625 J" 25.625 "$(awk 'BEGIN { print 0.5*2000*0.1^2 + 0.5*500*0.2^2 + 0.5*2000*0^2 + 0.5*500*0.15^2 }')"
if run spacecraft; then
    c="$T/spacecraft.csv"
    quoted manual_gallery_spacecraft_energy $P "ENERGY = 209.7895811 J" 209.7895811 "$(stat "$c" ENERGY first)"
    i=0
    for v in 108.2144 -2.0465 -4.4709; do i=$((i + 1)); n=$(echo PX PY PZ | cut -d' ' -f$i)
        quoted "manual_gallery_spacecraft_$n" $P "P = (108.2144, −2.0465, −4.4709) N·s" "$v" "$(stat "$c" "$n" first)"; done
    i=0
    for v in 83.7262 2.5719 676.9202; do i=$((i + 1)); n=$(echo HX HY HZ | cut -d' ' -f$i)
        quoted "manual_gallery_spacecraft_$n" $P "H = (83.7262, 2.5719, 676.9202) N·m·s" "$v" "$(stat "$c" "$n" first)"; done
    quoted manual_gallery_spacecraft_spin_min $P "B1.WZ swings between about 0.40 and 0.60 rad/s" 0.40 "$(stat "$c" B1.WZ min)"
    quoted manual_gallery_spacecraft_spin_max $P "B1.WZ swings between about 0.40 and 0.60 rad/s" 0.60 "$(stat "$c" B1.WZ max)"
    h=$(awk -v a="$(spread "$c" HX)" -v b="$(spread "$c" HY)" -v d="$(spread "$c" HZ)" -v n="$(awk -v x="$(stat "$c" HX first)" -v y="$(stat "$c" HY first)" -v z="$(stat "$c" HZ first)" 'BEGIN { print sqrt(x*x + y*y + z*z) }')" \
        'BEGIN { m = a; if (b > m) m = b; if (d > m) m = d; printf "%.3g", m / n }')
    order manual_gallery_spacecraft_H_drift "(about 1e-13 in practice)" 1e-13 "$h"
fi

# ---- robot arm ----------------------------------------------------------------------------------------
E0=$(awk 'BEGIN { printf "%.12g", 9.81*(20*0.25 + 8*0.95 + 4*1.7 + 2*(2.0 + 0.15*cos(0.3)*cos(0.2))) + 0.5*(500*0.5^2 + 200*0.7^2 + 20*0.2^2) }')
quoted manual_gallery_robot_energy0 $P "ENERGY(0) = 344.2095114 J" 344.2095114 "$E0"
if run robot_arm; then
    c="$T/robot_arm.csv"
    quoted manual_gallery_robot_energy0_run $P "ENERGY(0) = 344.2095114 J" 344.2095114 "$(stat "$c" ENERGY first)"
    for n in "H2.Q1 0.660833 0.661" "H3.Q1 0.831132 0.831" "H4.Q1 0.437772 0.438"; do
        set -- $n
        quoted "manual_gallery_robot_final_${1}" $P "q_shoulder = 0.660833, q_elbow = 0.831132, q_wrist = 0.437772 rad" "$2" "$(stat "$c" "$1" last)"
        quoted "manual_gallery_robot_final_${1}_short" $P "(0.661, 0.831, 0.438 rad and 0)" "$3" "$(stat "$c" "$1" last)"
    done
    d=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) k[$i] = i; next } /^#/ { next }
        { e = $k["ENERGY"] - $k["WORK"]; if (!n++) e0 = e; d = e - e0; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }' "$c")
    order manual_gallery_robot_energy_work "(about 3e-12 J in practice)" 3e-12 "$d"
fi

# ---- coupled pendulums -----------------------------------------------------------------------------------
read -r wa wb tb rt < <(awk 'BEGIN { wa = sqrt(9.81/0.8 + 0.5/(0.5*0.64)); wb = sqrt(wa*wa + 2*2/0.5); t = 3.141592653589793 / (wb - wa)
    printf "%.12g %.12g %.12g %.12g\n", wa, wb, t, 2 * t }')
quoted manual_gallery_spring_wa $P "ωa = 3.718198 rad/s" 3.718198 "$wa"
quoted manual_gallery_spring_wb $P "ωb = 4.671723 rad/s" 4.671723 "$wb"
quoted manual_gallery_spring_transfer $P "π/(ωb − ωa) = 3.29 s and back again in 6.59 s" 3.29 "$tb"
quoted manual_gallery_spring_back $P "π/(ωb − ωa) = 3.29 s and back again in 6.59 s" 6.59 "$rt"
quoted manual_gallery_spring_rest $P "the rest energy −2 m g l = −7.848 J" -7.848 "$(awk 'BEGIN { print -2*0.5*9.81*0.8 }')"
if run spring_mechanism; then
    c="$T/spring_mechanism.csv"
    eosc=$(awk -v e="$(stat "$c" ENERGY first)" 'BEGIN { printf "%.6g", e + 2*0.5*9.81*0.8 }')
    quoted manual_gallery_spring_osc_energy $P "oscillation energy (about 1.14e-3 J)" 1.14e-3 "$eosc"
    # the swing's transfer: H2.Q1's first and H1.Q1's second envelope maxima (largest |q| within a beat)
    dev=$(awk -F, -v wa="$wa" -v wb="$wb" 'NR > 1 && !/^#/ { t = $1; a = 0.01 * (cos(wa*t) + cos(wb*t)); b = 0.01 * (cos(wa*t) - cos(wb*t))
        d = $2 - a; if (d < 0) d = -d; if (d > m) m = d; d = $3 - b; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.4g", 100 * m / 0.02 }' "$c")
    quoted manual_gallery_spring_deviation $P "The measured deviation, about 0.25 %" 0.25 "$dev" 0.05
    # with the bushing's KRX set to 0 the deviation passes 100 %
    awk '/^BUSHING/ { b = 1 } b && /^\+/ && ++k == 1 { $0 = substr($0, 1, 44) sprintf("%-12s", "0.0") substr($0, 57); b = 0 } { print }' data/spring_mechanism.dat > "$T/nokrx.dat"
    if "$BIN/treetops" "$T/nokrx.dat" > /dev/null 2>&1; then
        dev0=$(awk -F, -v wa="$wa" -v wb="$wb" 'NR > 1 && !/^#/ { t = $1; a = 0.01 * (cos(wa*t) + cos(wb*t)); b = 0.01 * (cos(wa*t) - cos(wb*t))
            d = $2 - a; if (d < 0) d = -d; if (d > m) m = d; d = $3 - b; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.4g", 100 * m / 0.02 }' "$T/nokrx.csv")
        if _flat < "$P" | grep -qF "With the bushing's KRX set to 0 the deviation grows to over 100 %" && awk -v d="$dev0" 'BEGIN { exit !(d > 100) }'; then
            pass "manual_gallery_spring_without_krx ($dev0 %)"
        else fail manual_gallery_spring_without_krx "deviation without KRX $dev0 %"; fi
    else fail manual_gallery_spring_without_krx "the deck without KRX does not run"; fi
fi
