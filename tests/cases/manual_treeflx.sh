#!/usr/bin/env bash
# The numbers of manual/treeflx.md: the cantilever accuracy table of §7 (for
# each row NE, the three bending frequencies treeflx prints, rounded as on the
# page, and their errors against the Euler–Bernoulli values
# (βL)²/(2π)·√(EI/(mL⁴)), βL the roots of cos βL cosh βL = −1, Blevins Table
# 8-1, for L = 2, EI = 1e4, m = 1.5); the second table of §7 (free–free,
# pinned–free, tip mass, torsion); and the free vibration of §6 in treetops.
# Then the rest of the page: the file written by the first command, the free
# beam's modes, the listing's body block, the exact values, the NE = 6 ratio for
# three beams, the axial mode, the second table's errors, rotary inertia.
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}/treeflx
PAGE=manual/treeflx.md
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }

rows=$(sed -n '/^## 7\. Accuracy/,/^## 8\./p' "$PAGE" | grep -E '^\| [0-9]+ \| [0-9.]+ \|')
[ -n "$rows" ] || { fail manual_treeflx_table "no table rows found in $PAGE §7"; exit 0; }
while IFS= read -r row; do
    ne=$(echo "$row" | awk -F'|' '{ gsub(/ /, "", $2); print $2 }')
    got=$("$BIN" --length 2 --ei 1e4 --gj 5e3 --ea 1e9 --mass-per-length 1.5 --elements "$ne" --modes 6 2>/dev/null |
          sed -n 's/^\$ treeflx: mode \([135]\) \([^ ]*\) Hz.*/\2/p' | tr '\n' ' ')
    if echo "$row" | awk -F'|' -v got="$got" '
        function pct(s) { gsub(/[ %−]/, "", s); return s + 0 }
        BEGIN { b[1] = 1.875104068711961; b[2] = 4.694091132974175; b[3] = 7.854757438237613 }
        { split(got, g, " "); ok = (length(g) >= 3)
          for (k = 1; k <= 3 && ok; ++k) {
              page = $(2*k + 1) + 0; e = $(2*k + 2)
              digits = length($(2*k + 1)) - index($(2*k + 1), ".") - 1
              if (sprintf("%." digits "f", g[k]) + 0 != page) ok = 0
              fe = b[k]^2 * sqrt(1e4 / (1.5 * 16)) / (2 * 3.141592653589793)
              err = 100 * (g[k] / fe - 1); pe = -pct(e)
              # the page rounds the error to 3 significant digits
              if ((err - pe) / pe > 0.006 || (err - pe) / pe < -0.006) ok = 0 } }
        END { exit !ok }'; then
        pass "manual_treeflx_table_ne$ne"
    else
        fail "manual_treeflx_table_ne$ne" "page row '$row', treeflx gives $got"
    fi
done <<< "$rows"

# The second table of §7: each value as printed on the page, against treeflx and
# against the exact value (the βL of Blevins Table 8-1, the tip-mass frequency
# equation, the quarter-wave torsion frequency).
BEAM=(--length 2 --ei 1e4 --gj 5e3 --ea 1e9 --mass-per-length 1.5)
exact() { awk -v b="$1" 'BEGIN { printf "%.10g", b*b*sqrt(1e4/(1.5*16))/(2*3.141592653589793) }'; }
# other NAME PAGEVALUE EXACT MODE treeflx-args...: PAGEVALUE is on the page, treeflx's
# mode MODE rounds to it, and it is below EXACT by less than 3.5 %
other() {
    local name=$1 value=$2 ref=$3 mode=$4; shift 4
    local got
    got=$("$BIN" "$@" 2>/dev/null | sed -n "s/^\\\$ treeflx: mode $mode \\([^ ]*\\) Hz.*/\\1/p")
    if ! grep -qF -- "$value Hz" "$PAGE"; then fail "$name" "$value Hz is not on the page"; return; fi
    if awk -v g="$got" -v v="$value" -v r="$ref" 'BEGIN { d = length(v) - index(v, "."); ok = (sprintf("%." d "f", g) + 0 == v + 0); e = g / r - 1; exit !(ok && e < 0 && e > -0.035) }'; then
        pass "$name"
    else fail "$name" "treeflx gives $got, page $value, exact $ref"; fi
}
other manual_treeflx_free_ne10 70.5158 "$(exact 4.730040744862704)" 1 "${BEAM[@]}" --bc free --elements 10
other manual_treeflx_free_ne40 72.5445 "$(exact 4.730040744862704)" 1 "${BEAM[@]}" --bc free --elements 40
other manual_treeflx_pinned_ne10 49.4435 "$(exact 3.926602312047919)" 1 "${BEAM[@]}" --bc pinned --elements 10
other manual_treeflx_pinned_ne40 50.0487 "$(exact 3.926602312047919)" 1 "${BEAM[@]}" --bc pinned --elements 40
tip=$(awk 'function ch(x) { return (exp(x) + exp(-x))/2 } function sh(x) { return (exp(x) - exp(-x))/2 }
    function g(b) { return 1 + cos(b)*ch(b) + b*(cos(b)*sh(b) - sin(b)*ch(b)) }
    BEGIN { lo = 0.5; hi = 1.8; for (i = 0; i < 100; ++i) { m = (lo + hi)/2; if (g(lo)*g(m) <= 0) hi = m; else lo = m } printf "%.16g", lo }')
other manual_treeflx_tip_mass_ne40 5.05894 "$(exact "$tip")" 1 "${BEAM[@]}" --tip-mass 3 --elements 40
other manual_treeflx_torsion_ne40 27.9491 "$(awk 'BEGIN { printf "%.10g", sqrt(5e3/0.1)/8 }')" 3 \
    "${BEAM[@]}" --rotary 0.1 --rotary-bending 0.05 --elements 40 --modes 3
for v in 72.6849 50.0897 5.05925 27.9508; do
    case $v in
        72.6849) r=$(exact 4.730040744862704) ;; 50.0897) r=$(exact 3.926602312047919) ;;
        5.05925) r=$(exact "$tip") ;; 27.9508) r=$(awk 'BEGIN { printf "%.10g", sqrt(5e3/0.1)/8 }') ;;
    esac
    if grep -qF -- "$v Hz" "$PAGE" && awk -v v="$v" -v r="$r" 'BEGIN { d = length(v) - index(v, "."); exit !(sprintf("%." d "f", r) + 0 == v + 0) }'; then
        pass "manual_treeflx_exact_$v"
    else fail "manual_treeflx_exact_$v" "exact value $r"; fi
done

# §6: the mast of §4 in free vibration: E1.1 at the damped frequency of its MODE card.
SIM=${TT_BIN:-$PWD/build}/treetops
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_treeflx.XXXXXX")
trap 'rm -rf "$T"' EXIT
printf 'length = 2\nei = 1e4\ngj = 5e3\nea = 1e7\nmass-per-length = 1.5\nelements = 10\nmodes = 4\nzeta = 0.005\nbody = 1\nwith-body\n' > "$T/mast.txt"
"$BIN" "$T/mast.txt" -o "$T/mast.dat" 2> /dev/null
printf 'TITLE   mast\nINCLUDE mast.dat\nHINGE   1           0           0           GIMBAL\nMINIT   1           1           0.01\nTIME    0.0         1.0         0.001\nOUTPUT  E1.1        N1.11.Y     ENERGY      WORK\n' > "$T/vib.dat"
if (cd "$T" && "$SIM" vib.dat > /dev/null 2>&1); then
    f=$(awk -F, 'NR > 2 && p < 0 && $2 >= 0 { t = pt - p * ($1 - pt) / ($2 - p); n++; if (n == 1) t1 = t; tl = t } NR > 1 { pt = $1; p = $2 } END { printf "%.6f", (n - 1) / (tl - t1) }' "$T/vib.csv")
    ew=$(awk -F, 'NR > 1 { e = $4 - $5; if (NR == 2) { a = e; m = 0 } d = e - a; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.16g %.3g", a, m }' "$T/vib.csv")
    if [ "$f" = 11.370294 ] && grep -qF "$f Hz" "$PAGE"; then pass manual_treeflx_mast_frequency
    else fail manual_treeflx_mast_frequency "E1.1 at $f Hz"; fi
    if awk -v a="${ew% *}" -v m="${ew#* }" 'BEGIN { exit !(a - 0.2552019707521648 < 1e-15 && a - 0.2552019707521648 > -1e-15 && m < 1e-12) }'; then
        pass manual_treeflx_mast_energy
    else fail manual_treeflx_mast_energy "ENERGY - WORK: start and drift $ew"; fi
else fail manual_treeflx_mast_runs "treetops failed"; fi

# ---- the other outputs and numbers of the page ----------------------------------------
. tests/manual_lib.sh
TF=${TT_BIN:-$PWD/build}/treeflx
# §2: the file written by the command at the top, line by line where the page has them (… elides)
"$TF" --length 2 --ei 1e4 --gj 5e3 --ea 1e7 --mass-per-length 1.5 --elements 10 --modes 4 --with-body -o "$T/top.dat" 2> /dev/null
fenced_block "$PAGE" '$ treeflx: uniform Euler-Bernoulli beam, lumped mass, unit modal mass' > "$T/exp_top"
missing=""
while IFS= read -r line; do [ "$line" = "…" ] && continue; grep -qxF -- "$line" "$T/top.dat" || missing="$missing [$line]"; done < "$T/exp_top"
order=$(grep -vxF '…' "$T/exp_top" | while IFS= read -r l; do grep -nxF -- "$l" "$T/top.dat" | head -1 | cut -d: -f1; done | awk 'NR > 1 && $1 <= p { bad = 1 } { p = $1 } END { print bad ? "no" : "yes" }')
if [ -z "$missing" ] && [ "$order" = yes ]; then pass manual_treeflx_file_lines
else fail manual_treeflx_file_lines "not in treeflx's file (or out of order):$missing"; fi
tip=$(awk -F, '/^SHAPE,1,1,11,/ { print $6 }' "$T/top.dat")
quoted manual_treeflx_tip_translation "$PAGE" "The tip translation in mode 1 is 1.1502 per unit modal coordinate" 1.1502 "$tip"
quoted manual_treeflx_tip_continuous "$PAGE" "it would be 2/√(m L) = 1.1547" 1.1547 "$(awk 'BEGIN { print 2 / sqrt(3) }')"
# §5: the free beam's rigid and flexible modes
page_command "$PAGE" "build/treeflx --length 2 --ei 1e4 --gj 5e3 --ea 1e9 --mass-per-length 1.5 \\" > "$T/cmd_free"
awk -v m='$ build/treeflx --length 2 --ei 1e4 --gj 5e3 --ea 1e9 --mass-per-length 1.5 \' '/^[ ]*(```|~~~)/ { if (on) exit; fence = !fence; next }
    on { if (/^[ ]+/) next; print; next } fence && $0 == m { on = 1 }' "$PAGE" > "$T/exp_free"
# (the page's build/treeflx is the treeflx under test: build-asan/ under make check-asan)
sed "s|build/treeflx|$TF|" "$T/cmd_free" > "$T/cmd_free_here"
(cd "$(dirname "$TF")/.." && bash "$T/cmd_free_here") > "$T/act_all" 2>&1
# the page elides modes 2–4 (rigid like 1 and 5)
awk '/mode [234] / && /rigid/ { if (!e++) print "…"; next } { print }' "$T/act_all" > "$T/act_free"
same_block manual_treeflx_free_modes "$T/exp_free" "$T/act_free" 1e-12
# §6: the listing's FLEX body block for the mast
if [ -s "$T/vib.out" ]; then
    fenced_block "$PAGE" "  BODY 1 (FLEX), hinge to N" > "$T/exp_body"
    n=$(wc -l < "$T/exp_body")
    grep -A $((n - 1)) '^  BODY 1 (FLEX), hinge to N' "$T/vib.out" > "$T/act_body"
    same_block manual_treeflx_listing_body "$T/exp_body" "$T/act_body" 1e-6
fi
quoted manual_treeflx_lumped_inertia "$PAGE" "adds m L Le²/6 = 0.02" 0.02 "$(awk 'BEGIN { print 1.5 * 2 * 0.2^2 / 6 }')"
quoted manual_treeflx_damped "$PAGE" "frequency 11.370437 × √(1 − 0.005²) = 11.370294 Hz" 11.370294 "$(awk 'BEGIN { printf "%.10g", 11.370436610892874 * sqrt(1 - 0.005^2) }')"
# §7: the exact values and the NE = 6 ratio for three beams
for k in "1 1.875104068711961 11.42261" "2 4.694091132974175 71.58426" "3 7.854757438237613 200.43800"; do
    set -- $k
    quoted "manual_treeflx_exact_mode$1" "$PAGE" "they are 11.42261, 71.58426 and 200.43800 Hz" "$3" "$(awk -v b="$2" 'BEGIN { printf "%.10g", b*b*sqrt(1e4/(1.5*16))/(2*3.141592653589793) }')"
done
ratio() {   # L EI m: NE = 6 first frequency over the Euler–Bernoulli one
    local f; f=$("$TF" --length "$1" --ei "$2" --gj 1e3 --ea 1e9 --mass-per-length "$3" --elements 6 --modes 2 2> /dev/null | sed -n 's/^\$ treeflx: mode 1 \([^ ]*\) Hz.*/\1/p')
    awk -v f="$f" -v L="$1" -v EI="$2" -v m="$3" 'BEGIN { printf "%.12g", f / (1.875104068711961^2 * sqrt(EI / (m * L^4)) / (2*3.141592653589793)) }'
}
quoted manual_treeflx_ne6_ratio_mast "$PAGE" "NE = 6 gives 0.987416030 × f_1" 0.987416030 "$(ratio 2 1e4 1.5)"
quoted manual_treeflx_ne6_ratio_link "$PAGE" "NE = 6 gives 0.987416030 × f_1" 0.987416030 "$(ratio 1.2 2000 3)"
quoted manual_treeflx_ne6_ratio_array "$PAGE" "NE = 6 gives 0.987416030 × f_1" 0.987416030 "$(ratio 5 1000 2)"
# modes 1–6 are the three bending pairs; without rotary inertia there is no torsion mode, so mode 7 is axial
axial=$("$TF" --length 2 --ei 1e4 --gj 5e3 --ea 1e7 --mass-per-length 1.5 --elements 10 --modes 8 2> /dev/null | sed -n 's/^\$ treeflx: mode 7 \([^ ]*\) Hz.*/\1/p')
quoted manual_treeflx_axial "$PAGE" "the first axial mode, at 322 Hz" 322 "$axial"
for row in "free 4.730041 72.6849 70.5158 72.5445 −2.98 −0.193" "pinned 3.926602 50.0897 49.4435 50.0487 −1.29 −0.082"; do
    set -- $row
    quoted "manual_treeflx_${1}_ne10_error" "$PAGE" "$4 Hz ($6 %)" "$6" "$(awk -v a="$4" -v e="$3" 'BEGIN { print 100 * (a / e - 1) }')"
    quoted "manual_treeflx_${1}_ne40_error" "$PAGE" "$5 Hz ($7 %)" "$7" "$(awk -v a="$5" -v e="$3" 'BEGIN { print 100 * (a / e - 1) }')"
done
quoted manual_treeflx_tipmass_error "$PAGE" "5.05894 Hz (−0.006 %)" -0.006 "$(awk 'BEGIN { print 100 * (5.05894 / 5.05925 - 1) }')"
quoted manual_treeflx_torsion_error "$PAGE" "27.9491 Hz (−0.006 %)" -0.006 "$(awk 'BEGIN { print 100 * (27.9491 / 27.9508 - 1) }')"
rb=$("$TF" --length 2 --ei 1e4 --gj 5e3 --ea 1e9 --mass-per-length 1.5 --rotary-bending 0.05 --elements 40 --modes 2 2> /dev/null | sed -n 's/^\$ treeflx: mode 1 \([^ ]*\) Hz.*/\1/p')
quoted manual_treeflx_rotary_bending "$PAGE" "the first one of this beam is 11.2040 Hz instead of 11.4193 Hz at NE = 40" 11.2040 "$rb"
quoted manual_treeflx_rotary_bending_ref "$PAGE" "the first one of this beam is 11.2040 Hz instead of 11.4193 Hz at NE = 40" 11.4193 \
    "$("$TF" --length 2 --ei 1e4 --gj 5e3 --ea 1e9 --mass-per-length 1.5 --elements 40 --modes 2 2> /dev/null | sed -n 's/^\$ treeflx: mode 1 \([^ ]*\) Hz.*/\1/p')"
# treeflx(1) quotes the NE = 10 errors, and "a quarter of that with 20"
MAN=manual/man/treeflx.1
read -r e1 e2 e3 < <(grep -E '^\| 10 \| ' "$PAGE" | awk -F'|' '{ for (i = 4; i <= 8; i += 2) { x = $i; gsub(/[ %−]/, "", x); printf "%s ", x } print "" }')
read -r q1 q2 q3 < <(grep -E '^\| 20 \| ' "$PAGE" | awk -F'|' '{ for (i = 4; i <= 8; i += 2) { x = $i; gsub(/[ %−]/, "", x); printf "%s ", x } print "" }')
if grep -qF 'error about \-0.46\ %, \-1.6\ %, \-2.6\ % for the first' "$MAN" && grep -qF 'a quarter of that with 20' "$MAN" &&
   awk -v a="$e1" -v b="$e2" -v c="$e3" -v x="$q1" -v y="$q2" -v z="$q3" 'function near(u, v, t) { return (u - v <= t + 1e-9 && v - u <= t + 1e-9) }
       BEGIN { exit !(near(a, 0.46, 0.005) && near(b, 1.6, 0.05) && near(c, 2.6, 0.05) && near(x / a, 0.25, 0.01) && near(y / b, 0.25, 0.01) && near(z / c, 0.25, 0.01)) }'; then
    pass "manual_treeflx_man_page_errors (NE 10: $e1 $e2 $e3 %, NE 20: $q1 $q2 $q3 %)"
else fail manual_treeflx_man_page_errors "table NE 10: $e1 $e2 $e3, NE 20: $q1 $q2 $q3"; fi
