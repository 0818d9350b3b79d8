#!/usr/bin/env bash
# treeplot command line: a hand-made .csv of known sines plotted as text (axis
# range numbers, panel count and grouping, 80x24 per panel, the incomplete
# note), PNG and SVG through gnuplot when it is installed, the text fallback
# without gnuplot, and errors (exit 2, message naming the problem).
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}/treeplot
T=$(mktemp -d "${TMPDIR:-/tmp}/treeplot_test.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
check() { if eval "$2"; then pass "$1"; else fail "$1" "$3"; fi; }

# H1.Q1 = 0.5 sin(2πt), H1.U1 = π cos(2πt) (its rate), ENERGY constant -8.5,
# WORK = t; t = 0…2 s every 0.01 s (the extremes ±0.5 and ±π fall on rows).
awk 'BEGIN { pi = 3.141592653589793; print "TIME,H1.Q1,H1.U1,ENERGY,WORK"
    for (i = 0; i <= 200; i++) { t = i / 100
        printf "%.17g,%.17g,%.17g,%.17g,%.17g\n", t, 0.5 * sin(2*pi*t), pi * cos(2*pi*t), -8.5, t } }' > "$T/sine.csv"

# Without a listing a hinge coordinate may turn or slide.
"$BIN" "$T/sine.csv" H1.Q1 H1.U1 --ascii > "$T/nolist.txt" 2>&1
check treeplot_units_without_listing "grep -q '^Panel 1/2: Hinge coordinates \\[rad or m\\]\$' '$T/nolist.txt' && grep -q '^Panel 2/2: Hinge rates \\[rad/s or m/s\\]\$' '$T/nolist.txt'" \
    "$(grep '^Panel' "$T/nolist.txt" | tr '\n' ';')"
# The listing next to the .csv (its tree lines) says hinge 1 has one rotation.
cat > "$T/sine.out" <<'EOT'
===============================================================================
TREETOPS  Known sines
===============================================================================
Tree:
  N (inertial frame, body 0)
  `-- body 1 RIGID at node 0 (GIMBAL 1R 1T)
EOT
"$BIN" "$T/sine.csv" h1.q1 H1.U1 energy WORK --ascii > "$T/a.txt" 2> "$T/err"
rc=$?
check treeplot_ascii_exit "[ $rc -eq 0 ]" "exit $rc: $(head -3 "$T/err")"
check treeplot_ascii_panels "[ \$(grep -c '^Panel [0-9]/3: ' '$T/a.txt') -eq 3 ]" \
    "expected 3 panels (angles, rates, energy/work): $(grep '^Panel' "$T/a.txt" | tr '\n' ';')"
check treeplot_ascii_angle_units "grep -q '^Panel 1/3: .*\\[rad\\]\$' '$T/a.txt'" "panel 1 not in rad"
check treeplot_ascii_rate_units "grep -q '^Panel 2/3: .*\\[rad/s\\]\$' '$T/a.txt'" "panel 2 not in rad/s"
check treeplot_ascii_energy_units "grep -q '^Panel 3/3: .*\\[J\\]\$' '$T/a.txt'" "panel 3 not in J"
# y axis: top label the maximum, bottom the minimum, the middle one halfway
panel() { awk -v n="$1" '/^Panel /{p++} p==n' "$T/a.txt"; }
ylabels() { panel "$1" | sed -n 's/^ *\([-0-9.e+]*\)|.*/\1/p' | grep . | tr '\n' ' '; }
check treeplot_ascii_angle_range "[ \"\$(ylabels 1)\" = '0.5 0 -0.5 ' ]" "angle axis labels: $(ylabels 1)"
check treeplot_ascii_rate_range "[ \"\$(ylabels 2)\" = '3.142 0 -3.142 ' ]" "rate axis labels: $(ylabels 2)"
check treeplot_ascii_energy_range "[ \"\$(ylabels 3)\" = '2 -3.25 -8.5 ' ]" "energy axis labels: $(ylabels 3)"
check treeplot_ascii_time_axis "panel 1 | grep -Eq '^  TIME \\[s\\] 0 +1 +2\$'" "time axis not 0 … 1 … 2"
check treeplot_ascii_minmax "panel 1 | grep -Eq 'H1.Q1 +min -0.5 \\(t=0.75\\) max 0.5 \\(t=0.25\\)'" \
    "legend min/max of H1.Q1: $(panel 1 | grep 'H1.Q1')"
check treeplot_ascii_width "[ \$(awk 'length(\$0) > 80' '$T/a.txt' | wc -l) -eq 0 ]" "a line longer than 80 columns"
check treeplot_ascii_height "[ \$(panel 1 | grep -c .) -le 24 ] && [ \$(panel 3 | grep -c .) -le 24 ]" "a panel taller than 24 lines"
check treeplot_ascii_title "[ \"\$(head -1 '$T/a.txt')\" = 'Known sines' ]" "title is not the run title of the listing"
check treeplot_title_file_name "[ \"\$(head -1 '$T/nolist.txt')\" = '$T/sine.csv' ]" "without a listing the title is not the file name"

# ALL, --title, and the incomplete marker shown as a note.
cp "$T/sine.csv" "$T/bad.csv"
echo '# incomplete: t=2: singular mass matrix' >> "$T/bad.csv"
"$BIN" "$T/bad.csv" ALL --ascii --title 'Known sines' > "$T/all.txt" 2>&1
check treeplot_all_columns "[ \$(grep -Ec '^  [*+ox#@] (H1.Q1|H1.U1|ENERGY|WORK) ' '$T/all.txt') -eq 4 ]" "ALL did not plot the 4 columns"
check treeplot_title_option "[ \"\$(head -1 '$T/all.txt')\" = 'Known sines' ]" "--title not used"
check treeplot_incomplete_note "grep -qx 'note: run incomplete: t=2: singular mass matrix' '$T/all.txt'" "no incomplete note"
"$BIN" "$T/sine.csv" H1.Q1 -o "$T/q.txt" > /dev/null 2>&1
check treeplot_txt_file "grep -q '^Panel 1/1: ' '$T/q.txt'" "-o .txt did not write the text plot"

# A flat curve (constant, or varying below what six-digit labels show) gets a
# padded range with distinct labels: -8.5 ± 1; 1e-15 of rounding noise alike.
"$BIN" "$T/sine.csv" ENERGY --ascii > "$T/flat.txt" 2>&1
flat_labels() { sed -n 's/^ *\([-0-9.e+]*\)|.*/\1/p' "$1" | grep . | tr '\n' ' '; }
check treeplot_ascii_flat_range "[ \"\$(flat_labels '$T/flat.txt')\" = '-7.5 -8.5 -9.5 ' ]" "flat axis labels: $(flat_labels "$T/flat.txt")"
printf 'TIME,ENERGY\n0,-8.609084932144556\n1,-8.60908493214455\n2,-8.609084932144556\n' > "$T/nearflat.csv"
"$BIN" "$T/nearflat.csv" ENERGY --ascii > "$T/nearflat.txt" 2>&1
check treeplot_ascii_near_flat_range "[ \"\$(flat_labels '$T/nearflat.txt')\" = '-7.609 -8.609 -9.609 ' ]" \
    "near-flat axis labels: $(flat_labels "$T/nearflat.txt")"
# Labels that need an exponent still fit the 10-column field: every row's
# border stays in column 11, and the three labels differ.
printf 'TIME,S1\n0,1.23451e-05\n1,1.23459e-05\n2,1.23455e-05\n' > "$T/tiny.csv"
"$BIN" "$T/tiny.csv" S1 --ascii > "$T/tiny.txt" 2>&1
check treeplot_ascii_exponent_labels "[ \"\$(flat_labels '$T/tiny.txt')\" = '1.23459e-5 1.23455e-5 1.23451e-5 ' ] && [ \$(grep -E '^ *[-0-9.e+]*\\|' '$T/tiny.txt' | awk 'substr(\$0, 11, 1) != \"|\"' | wc -l) -eq 0 ]" \
    "labels: $(flat_labels "$T/tiny.txt"); rows: $(grep -E '^ *[-0-9.e+]*\|' "$T/tiny.txt" | cut -c1-12 | head -3 | tr '\n' ';')"
# A long title and a long note are wrapped within the 80 columns, every word kept.
long="A title far longer than the eighty columns of a terminal, which treeplot must wrap at a blank"
"$BIN" "$T/bad.csv" H1.Q1 --ascii --title "$long" > "$T/long.txt" 2>&1
check treeplot_ascii_long_title "[ \$(awk 'length(\$0) > 80' '$T/long.txt' | wc -l) -eq 0 ] && [ \"\$(sed -n '1,2p' '$T/long.txt' | tr '\n' ' ' | sed 's/ \$//')\" = '$long' ]" \
    "title lines: $(sed -n '1,3p' "$T/long.txt" | tr '\n' '|')"

# DOF 2 of that hinge is its translation: metres, in a panel of its own.
printf 'TIME,H1.Q1,H1.Q2,H1.F2\n0,0,0,1\n1,0.5,0.2,2\n' > "$T/slide.csv"
cp "$T/sine.out" "$T/slide.out"
"$BIN" "$T/slide.csv" ALL --ascii > "$T/s.txt" 2>&1
check treeplot_translation_units "[ \"\$(grep '^Panel' '$T/s.txt' | tr '\n' ';')\" = 'Panel 1/3: Angles [rad];Panel 2/3: Positions [m];Panel 3/3: Forces [N];' ]" \
    "$(grep '^Panel' "$T/s.txt" | tr '\n' ';')"

# More curves than a panel holds go to several panels of the same kind.
awk 'BEGIN { h = "TIME"; for (j = 1; j <= 8; j++) h = h ",N1." j ".X"; print h
    for (i = 0; i <= 10; i++) { r = i; for (j = 1; j <= 8; j++) r = r "," i*j; print r } }' > "$T/nodes.csv"
"$BIN" "$T/nodes.csv" ALL --ascii > "$T/n.txt" 2>&1
check treeplot_split_panels "[ \$(grep -c '^Panel [12]/2: Positions \\[m\\]\$' '$T/n.txt') -eq 2 ]" "8 positions not split in 2 panels"

# Pictures through gnuplot.
if command -v gnuplot > /dev/null; then
    "$BIN" "$T/bad.csv" H1.Q1 H1.U1 ENERGY WORK -o "$T/p.png" 2> "$T/err"
    rc=$?
    check treeplot_png "[ $rc -eq 0 ] && [ -s '$T/p.png' ] && [ \"\$(head -c 8 '$T/p.png' | od -An -tx1 | tr -d ' ')\" = 89504e470d0a1a0a ]" \
        "exit $rc, not a PNG: $(head -3 "$T/err")"
    "$BIN" "$T/sine.csv" ALL -o "$T/p.svg" 2> "$T/err"
    rc=$?
    check treeplot_svg "[ $rc -eq 0 ] && grep -q '<svg' '$T/p.svg'" "exit $rc, no <svg: $(head -3 "$T/err")"
    check treeplot_svg_labels "grep -q 'Angles \\[rad\\]' '$T/p.svg' && grep -q 'Energy and work \\[J\\]' '$T/p.svg'" "axis labels missing in the SVG"
    # Fixed margins: every panel's plot area starts at the same x (the left end of
    # each horizontal tick mark), whatever the width of its tick labels.
    "$BIN" "$T/sine.csv" H1.Q1 ENERGY WORK -o "$T/al.svg" 2> "$T/err"
    lefts=$(grep -oE "d='M[0-9.]+,([0-9.]+) L[0-9.]+,\1 M" "$T/al.svg" | sed -E "s/d='M([0-9.]+),.*/\1/" | sort -u | tr '\n' ' ')
    check treeplot_svg_panels_aligned "[ \$(echo $lefts | wc -w) -eq 1 ]" "y tick marks start at x = $lefts"
    # The flat ENERGY panel alone: its tick labels are all different.
    "$BIN" "$T/sine.csv" ENERGY -o "$T/flat.svg" 2> "$T/err"
    ticks=$(grep -A1 'text-anchor="end"' "$T/flat.svg" | grep -oE '<text>[^<]*</text>' | sed 's/<[^>]*>//g' | grep -v ENERGY)
    check treeplot_svg_flat_ticks "[ \$(echo \"\$ticks\" | wc -l) -ge 3 ] && [ \$(echo \"\$ticks\" | sort | uniq -d | wc -l) -eq 0 ]" \
        "tick labels: $(echo "$ticks" | tr '\n' ' ')"
    # A narrow range far from 0 (2e-5 of its value): more digits, so its tick labels differ too.
    printf 'TIME,S1\n0,1.00000\n1,1.00002\n2,1.00001\n' > "$T/narrow.csv"
    "$BIN" "$T/narrow.csv" S1 -o "$T/narrow.svg" 2> "$T/err"
    ticks=$(grep -A1 'text-anchor="end"' "$T/narrow.svg" | grep -oE '<text>[^<]*</text>' | sed 's/<[^>]*>//g' | grep -v S1)
    check treeplot_svg_narrow_ticks "[ \$(echo \"\$ticks\" | wc -l) -ge 3 ] && [ \$(echo \"\$ticks\" | sort | uniq -d | wc -l) -eq 0 ]" \
        "tick labels: $(echo "$ticks" | tr '\n' ' ')"
    # A long title and note are wrapped onto several lines, all of their text kept.
    "$BIN" "$T/bad.csv" H1.Q1 --title "$long $long" -o "$T/long.svg" 2> "$T/err"
    tl=$(grep -A1 'text-anchor="middle"' "$T/long.svg" | grep -oE '<text>[^<]*</text>' | sed 's/<[^>]*>//g' | sed -n '1,/singular mass matrix/p' | tr '\n' ' ' | sed 's/ $//')
    check treeplot_svg_long_title "[ \"\$tl\" = \"$long $long run incomplete: t=2: singular mass matrix\" ]" "title lines: $tl"
    check treeplot_no_temp_left "[ \$(ls -A '$T' | grep -c 'tmp') -eq 0 ]" "temporary file left in $T"
else
    echo "(gnuplot not installed: PNG and SVG cases skipped)"
fi
# Without gnuplot: the text plot on stdout, exit 1, no picture.
PATH=/nonexistent "$BIN" "$T/sine.csv" H1.Q1 -o "$T/none.png" > "$T/fb.txt" 2> "$T/err"
rc=$?
check treeplot_no_gnuplot "[ $rc -eq 1 ] && [ ! -e '$T/none.png' ] && grep -q gnuplot '$T/err' && grep -q '^Panel 1/1' '$T/fb.txt'" \
    "exit $rc: $(head -2 "$T/err")"

# Errors: exit 2 and a message naming the problem.
expect_error() {   # name, expected message fragment, args...
    local name=$1 frag=$2; shift 2
    "$BIN" "$@" > "$T/out" 2> "$T/err"
    local rc=$?
    check "$name" "[ $rc -eq 2 ] && grep -qF -- '$frag' '$T/err'" "exit $rc, stderr: $(head -2 "$T/err")"
}
expect_error treeplot_missing_file "$T/nothere.csv" "$T/nothere.csv" H1.Q1 --ascii
expect_error treeplot_unknown_name 'no column "H9.Q1"' "$T/sine.csv" H9.Q1 --ascii
expect_error treeplot_unknown_lists "available: H1.Q1 H1.U1 ENERGY WORK" "$T/sine.csv" H9.Q1 --ascii
expect_error treeplot_bad_option 'unknown option "--bogus"' "$T/sine.csv" H1.Q1 --bogus
expect_error treeplot_bad_extension "must end in .png, .svg or .txt" "$T/sine.csv" H1.Q1 -o "$T/p.jpg"
expect_error treeplot_o_needs_value "option -o needs a value" "$T/sine.csv" H1.Q1 -o
expect_error treeplot_no_names "no NAME given" "$T/sine.csv"
printf 'a,b\n1,2\n' > "$T/notcsv.csv"
expect_error treeplot_not_treetops "header does not start with TIME" "$T/notcsv.csv" b
printf 'TIME,X\n0,1\n0.1,zz\n' > "$T/badnum.csv"
expect_error treeplot_bad_number "badnum.csv:3: field 2 (X): not a number" "$T/badnum.csv" X
