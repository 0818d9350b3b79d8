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
#     the energy lost) against its run, rounded as on the page.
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
