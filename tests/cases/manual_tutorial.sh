#!/usr/bin/env bash
# What README.md and manual/tutorial.md show, against the programs:
#   - every program output the pages print (the make run summary, the first and
#     last rows of the .csv, the listing excerpt, the treetops --check summaries,
#     the terminal plots of treeplot, its error message), regenerated here by
#     the same commands and compared line by line (numbers in .csv rows and
#     listing tables to 1e-9 relative, the plots character for character);
#   - the page's awk one-liners, run as printed on the run's .csv, against the
#     output printed under them;
#   - the pendulum's numbers against physics: the period against the exact
#     4 K(sin(θ0/2)) / √(g/l) (K by the arithmetic-geometric mean, Abramowitz &
#     Stegun 17.6), the small-angle 2π√(l/g), the energy −m g l cos θ0;
#   - the arm's numbers (peak elbow angle, the mean angles over the last 4 s,
#     the energy lost) against its run, rounded as on the page;
#   - §7's flexible spacecraft: the treeflx and treetops commands as printed,
#     the eigenvalue one-liner's output, and the hand formulas of the page,
#     f = f_c / √(1 − 2 L²/M) for the symmetric and f_c / √(1 − 2 h²/I) for the
#     antisymmetric modes (momentum conservation with one mode per array), with
#     L, h and I summed here from the NODE and SHAPE cards treeflx wrote.
# Prints PASS/FAIL lines.
set -u
cd "$(dirname "$0")/../.."
TOP=$PWD
BIN=${TT_BIN:-$PWD/build}
. tests/manual_lib.sh
T=$(mktemp -d "${TMPDIR:-/tmp}/manual_tutorial.XXXXXX")
trap 'rm -rf "$T"' EXIT
TUT=manual/tutorial.md
RD=README.md

# The pages run from the top of the source tree with build/ and data/; here a
# copy of data/pendulum.dat in $T/data and build/ a link to the programs.
mkdir -p "$T/data"
cp data/pendulum.dat "$T/data/"
ln -s "$BIN" "$T/build"
cd "$T"

# ---- make run (tests/show_run.sh) ----------------------------------------------
page_block "$TOP/$TUT" "== treetops --check data/pendulum.dat" > exp_check
build/treetops --check data/pendulum.dat > act_check 2>&1
same_block manual_tutorial_make_run_check exp_check act_check
page_block "$TOP/$TUT" "== treetops data/pendulum.dat" > exp_run
build/treetops data/pendulum.dat > act_run 2>&1
same_block manual_tutorial_make_run_wrote exp_run act_run
page_block "$TOP/$TUT" "== first and last rows of data/pendulum.csv" > exp_rows
{ head -4 data/pendulum.csv; echo "..."; tail -2 data/pendulum.csv; } > act_rows
same_block manual_tutorial_make_run_rows exp_rows act_rows 1e-9
# §3: the same run
page_block "$TOP/$TUT" '$ build/treetops data/pendulum.dat' > exp_run3
same_block manual_tutorial_run exp_run3 act_run

# ---- README: the same run and the first rows ------------------------------------
page_block "$TOP/$RD" '$ head -3 data/pendulum.csv' > exp_head
head -3 data/pendulum.csv > act_head
same_block manual_readme_head exp_head act_head 1e-9
if grep -qxF 'treetops: wrote data/pendulum.out and data/pendulum.csv' "$TOP/$RD"; then pass manual_readme_wrote
else fail manual_readme_wrote "README does not show the run's message"; fi
# README's deck is data/pendulum.dat without its comments
grep -v '^\$' data/pendulum.dat > act_deck
fenced_block "$TOP/$RD" "TITLE   Simple pendulum" | grep -v '^\$' > exp_deck
same_block manual_readme_deck exp_deck act_deck

# ---- the pendulum's physics --------------------------------------------------------
period=$(awk 'function agm(a, b) { while (a - b > 1e-16 * a || b - a > 1e-16 * a) { c = (a + b) / 2; b = sqrt(a * b); a = c } return a }
    BEGIN { k = sin(0.25); K = 3.141592653589793 / (2 * agm(1, sqrt(1 - k * k))); printf "%.12g", 4 * K / sqrt(9.81) }')
small=$(awk 'BEGIN { printf "%.12g", 2 * 3.141592653589793 / sqrt(9.81) }')
energy=$(awk 'BEGIN { printf "%.12g", -9.81 * cos(0.5) }')
quoted manual_readme_period "$TOP/$RD" "with a period of about 2.038 s" 2.038 "$period"
quoted manual_readme_small_angle "$TOP/$RD" "2π/√9.81 ≈ 2.006 s" 2.006 "$small"
quoted manual_readme_energy "$TOP/$RD" "−9.81·cos 0.5 ≈ −8.609 J" -8.609 "$energy"
quoted manual_tutorial_exact_period "$TOP/$TUT" "4K(sin(θ0/2))/√(g/l) = 2.03787 s" 2.03787 "$period"
quoted manual_tutorial_small_angle "$TOP/$TUT" "2π√(l/g) would give 2.006 s" 2.006 "$small"
quoted manual_tutorial_energy "$TOP/$TUT" "−m g l cos θ0 = −8.609085 J" -8.609085 "$energy"

# ---- the listing excerpt of §4 ---------------------------------------------------------
fenced_block "$TOP/$TUT" "DERIVED MODEL DATA" > exp_list
n=$(wc -l < exp_list)
awk -v n="$n" '/^DERIVED MODEL DATA$/ { s = NR - 1 } { l[NR] = $0 } END { for (i = s; i < s + n; ++i) print l[i] }' data/pendulum.out > act_list
same_block manual_tutorial_listing exp_list act_list 1e-6

# ---- the awk one-liners of §4, run as printed ---------------------------------------------
# one NAME FIRSTLINE: runs the command and compares its output with the line under it
one() {
    page_command "$TOP/$TUT" "$2" > "cmd_$1"
    awk -v m="$2" '/^[ ]*(```|~~~)/ { if (on) exit; fence = !fence; next }
        on { if (/^[ ]+/) next; print; exit } fence && index($0, "$ " m) == 1 { on = 1 }' "$TOP/$TUT" > "exp_$1"
    bash "cmd_$1" > "act_$1" 2>&1
    same_block "manual_tutorial_$1" "exp_$1" "act_$1" "${3:-0}"
}
one period "awk -F, 'NR>2 && p<0"
one energy_minmax "awk -F, 'NR>1{if(NR==2){mn=\$4;mx=\$4}" 1e-13

# ---- treeplot of §5 -------------------------------------------------------------------------
page_block "$TOP/$TUT" '$ build/treeplot data/pendulum.csv H1.Q1' all > exp_plot
build/treeplot data/pendulum.csv H1.Q1 > act_plot 2>&1
same_block manual_tutorial_plot_pendulum exp_plot act_plot
page_block "$TOP/$TUT" '$ build/treeplot data/pendulum.csv H1.Q1 H1.U1 -o pendulum.png' > exp_png
build/treeplot data/pendulum.csv H1.Q1 H1.U1 -o pendulum.png > act_png 2>&1
same_block manual_tutorial_plot_png exp_png act_png

# ---- the arm of §6 -----------------------------------------------------------------------------
block_after "$TOP/$TUT" 'Save this as `arm.dat`' > arm.dat
page_block "$TOP/$TUT" '$ build/treetops --check arm.dat' > exp_acheck
build/treetops --check arm.dat > act_acheck 2>&1
same_block manual_tutorial_arm_check exp_acheck act_acheck
page_block "$TOP/$TUT" '$ build/treetops arm.dat' > exp_arun
build/treetops arm.dat > act_arun 2>&1
same_block manual_tutorial_arm_run exp_arun act_arun
page_block "$TOP/$TUT" '$ head -3 arm.csv' > exp_ahead
head -3 arm.csv > act_ahead
same_block manual_tutorial_arm_head exp_ahead act_ahead 1e-9
page_block "$TOP/$TUT" '$ build/treeplot arm.csv H1.Q1 H2.Q1 ENERGY WORK' all > exp_aplot
build/treeplot arm.csv H1.Q1 H2.Q1 ENERGY WORK > act_aplot 2>&1
same_block manual_tutorial_arm_plot exp_aplot act_aplot
page_block "$TOP/$TUT" '$ build/treeplot arm.csv H3.Q1' > exp_aerr
build/treeplot arm.csv H3.Q1 > act_aerr 2>&1
same_block manual_tutorial_treeplot_error exp_aerr act_aerr
quoted manual_tutorial_arm_elbow_peak "$TOP/$TUT" "the elbow bends up to 2.08 rad" 2.08 "$(stat arm.csv H2.Q1 max)"
quoted manual_tutorial_arm_mean_shoulder "$TOP/$TUT" "the angles average −0.62 and 1.49 rad" -0.62 "$(stat arm.csv H1.Q1 mean 6 10)"
quoted manual_tutorial_arm_mean_elbow "$TOP/$TUT" "the angles average −0.62 and 1.49 rad" 1.49 "$(stat arm.csv H2.Q1 mean 6 10)"
quoted manual_tutorial_arm_energy_lost "$TOP/$TUT" "ENERGY falls by 7.5 J in 10 s" 7.5 \
    "$(awk -v a="$(stat arm.csv ENERGY first)" -v b="$(stat arm.csv ENERGY last)" 'BEGIN { printf "%.12g", a - b }')"
# The ENERGY − WORK one-liner: the page's bound and the run's value are both at rounding level.
page_command "$TOP/$TUT" "awk -F, 'NR>1{e=\$7-\$8" > cmd_ew
got=$(bash cmd_ew 2>&1)
shown=$(awk '/^[ ]*(```|~~~)/ { if (on) exit; fence = !fence; next } on && !/^[ ]+/ { print; exit }
    fence && index($0, "$ awk -F, '"'"'NR>1{e=$7-$8") == 1 { on = 1 }' "$TOP/$TUT")
bound=$(echo "$shown" | sed -n 's/^max |ENERGY-WORK| = \([^ ]*\) J$/\1/p')
if [ -n "$bound" ] && echo "$got" | awk -v b="$bound" '{ v = $NF == "J" ? $(NF-1) : $NF } END { exit !(v + 0 < 1e-10 && b + 0 < 1e-10) }'; then
    pass "manual_tutorial_energy_minus_work (page $bound J, run: $got)"
else fail manual_tutorial_energy_minus_work "page shows \"$shown\", the run prints \"$got\""; fi

# ---- the flexible spacecraft of §7 -----------------------------------------------------------
block_after "$TOP/$TUT" 'Put the beam in a file `array.txt`' > array.txt
ran=0
while IFS= read -r cmd; do
    eval "${cmd#\$ }" > /dev/null 2>&1 && ran=$((ran + 1))
done < <(grep '^\$ build/treeflx array.txt' "$TOP/$TUT")
if [ "$ran" -eq 2 ] && [ -s array_plus.dat ] && [ -s array_minus.dat ]; then pass manual_tutorial_craft_treeflx
else fail manual_tutorial_craft_treeflx "the page's two treeflx commands did not both run ($ran)"; fi
page_block "$TOP/$TUT" "\$ grep -o 'mode . [0-9.]* Hz' array_plus.dat" > exp_cmodes
grep -o 'mode . [0-9.]* Hz' array_plus.dat > act_cmodes
same_block manual_tutorial_craft_modes exp_cmodes act_cmodes
block_after "$TOP/$TUT" 'Save this as `craft.dat`' > craft.dat
page_block "$TOP/$TUT" '$ build/treetops craft.dat' > exp_crun
build/treetops craft.dat > act_crun 2>&1
same_block manual_tutorial_craft_run exp_crun act_crun
eigcmd=$(grep "^\$ awk '/^Eigenvalues/" "$TOP/$TUT" | head -1)
# the lines under the command on the page (page_block's awk -v would read its \n)
awk 'on && /^```/ { exit } on { print } index($0, "$ awk '"'"'/^Eigenvalues/") == 1 { on = 1 }' "$TOP/$TUT" > exp_ceig
eval "${eigcmd#\$ }" > act_ceig 2>&1
same_block manual_tutorial_craft_eigenvalues exp_ceig act_ceig
# L = Σ m φx and h_l = |Σ m y φx| of mode 1, Σ m (0.5 + y)² and the mass, from array_plus.dat
read -r L hl Iarm marr < <(awk -F'[, ]+' '
    /^NODE/ { m[$3] = $7; y[$3] = $5; M += $7; I += $7 * (0.5 + $5) ^ 2 }
    /^SHAPE/ && $3 == 1 { L += m[$4] * $5; h += m[$4] * y[$4] * $5 }
    END { printf "%.12g %.12g %.12g %.12g\n", L, (h < 0 ? -h : h), I, M }' array_plus.dat)
fc1=$(sed -n 's/^\$ treeflx: mode 1 \([^ ]*\) Hz.*/\1/p' array_plus.dat)
fc2=$(sed -n 's/^\$ treeflx: mode 2 \([^ ]*\) Hz.*/\1/p' array_plus.dat)
quoted manual_tutorial_craft_L "$TOP/$TUT" "L = 1.912199 kg" 1.912199 "$L"
quoted manual_tutorial_craft_hl "$TOP/$TUT" "h_l = 5.593344 kg·m" 5.593344 "$hl"
quoted manual_tutorial_craft_Iarm "$TOP/$TUT" "Σ m_n r_n² = 45.75 kg·m²" 45.75 "$Iarm"
quoted manual_tutorial_craft_mass "$TOP/$TUT" "the total mass M = 112 kg" 112 "$(awk -v m="$marr" 'BEGIN { print 100 + 2 * m }')"
h=$(awk -v a="$hl" -v L="$L" 'BEGIN { printf "%.12g", a + 0.5 * L }')
quoted manual_tutorial_craft_h "$TOP/$TUT" "= 6.549444 kg·m" 6.549444 "$h"
# formula FC X DEN: FC / sqrt(1 - 2 X² / DEN)
formula() { awk -v f="$1" -v x="$2" -v d="$3" 'BEGIN { printf "%.12g", f / sqrt(1 - 2 * x * x / d) }'; }
Mtot=$(awk -v m="$marr" 'BEGIN { print 100 + 2 * m }')
fs1=$(formula "$fc1" "$L" "$Mtot"); fa1=$(formula "$fc1" "$h" "$(awk -v i="$Iarm" 'BEGIN { print 50 + 2 * i }')")
fs2=$(formula "$fc2" "$L" "$Mtot"); fa2=$(formula "$fc2" "$h" "$(awk -v i="$Iarm" 'BEGIN { print 40 + 2 * i }')")
quoted manual_tutorial_craft_formula_sym "$TOP/$TUT" "/ 112) = 0.65577 Hz" 0.65577 "$fs1"
quoted manual_tutorial_craft_formula_anti "$TOP/$TUT" "/ 141.5) = 1.01042 Hz" 1.01042 "$fa1"
quoted manual_tutorial_craft_formula_mode2 "$TOP/$TUT" "gives 1.31154 Hz and 2.15069 Hz" 1.31154 "$fs2"
quoted manual_tutorial_craft_formula_mode2_anti "$TOP/$TUT" "gives 1.31154 Hz and 2.15069 Hz" 2.15069 "$fa2"
# and the linear model against the formulas, to 1e-6 relative
lin=$(awk '/^Eigenvalues/ { on = 1 } on && $3 + 0 > 0 && $4 + 0 > 0.01 { printf "%.10g ", $3 / (2 * 3.141592653589793) }' craft.lin)
i=0
for ref in "$fs1" "$fa1" "$fs2" "$fa2"; do
    i=$((i + 1)); got=$(echo "$lin" | awk -v k=$i '{ print $k }')
    if awk -v g="$got" -v r="$ref" 'BEGIN { d = (g - r) / r; if (d < 0) d = -d; exit !(g != "" && d < 1e-6) }'; then
        pass "manual_tutorial_craft_linear_vs_formula_$i ($got Hz, formula $ref Hz)"
    else fail "manual_tutorial_craft_linear_vs_formula_$i" "linear model $got Hz, formula $ref Hz"; fi
done
quoted manual_tutorial_craft_fc "$TOP/$TUT" "= 0.633998 Hz / √(1 − 2 · 1.912199²" 0.633998 "$fc1"

# ---- §2.1: the pendulum from treeset's questions --------------------------------------------
block_after "$TOP/$TUT" 'as `pend.answers`' > pend.answers
build/treeset --plain mypendulum.dat < pend.answers > treeset.log 2>&1
grep -v '^\$' data/pendulum.dat > pend.nocomments
if cmp -s pend.nocomments mypendulum.dat; then pass manual_tutorial_treeset_pendulum
else fail manual_tutorial_treeset_pendulum "$(diff pend.nocomments mypendulum.dat | head -5 | tr '\n' '|')"; fi
# the page's excerpt of the questions: the first lines of the session as printed
awk 'on && /^```/ { exit } on { print } /^--- title ---$/ && !on { on = 1; print }' "$TOP/$TUT" > exp_questions
head -n "$(wc -l < exp_questions)" treeset.log > act_questions
same_block manual_tutorial_treeset_questions exp_questions act_questions
page_block "$TOP/$TUT" "\$ grep -v '^\\\$' data/pendulum.dat | diff - mypendulum.dat && echo same" > exp_same
(grep -v '^\$' data/pendulum.dat | diff - mypendulum.dat && echo same) > act_same 2>&1
same_block manual_tutorial_treeset_same exp_same act_same
