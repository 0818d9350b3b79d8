#!/usr/bin/env bash
# Names are never commands, and outputs never follow planted files (issue 18):
# treetops --plot with a deck/prefix name full of shell syntax, treeplot with
# column names and a title full of gnuplot command syntax, and symlinks planted
# at the temporary names the old writers used (NAME.tmp.<pid>).
set -u
cd "$(dirname "$0")/../.."
SRC=$PWD
BIN=${TT_BIN:-$PWD/build}
T=$(mktemp -d "${TMPDIR:-/tmp}/output_safety.XXXXXX")
trap 'rm -rf "$T"' EXIT

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
is_png() { [ "$(head -c 8 "$1" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
markers() { ls "$T"/w 2>/dev/null | grep -c '^marker' || true; }

mkdir -p "$T/w"
# 1. treetops --plot: each piece of shell syntax would create a marker file if
# the name reached a shell (quote breaking out, ;, $( ), backquotes).
name="p'; touch marker1; echo 'x \$(touch marker2) \`touch marker3\` \"q\" sp"
cp "$SRC/data/pendulum.dat" "$T/w/$name.dat"
(cd "$T/w" && "$BIN/treetops" --plot "$name.dat" > "$T/plot.log" 2>&1)
rc=$?
if [ "$rc" -eq 0 ] && is_png "$T/w/$name.png"; then pass "safety/plot_odd_name: the plot of a deck with shell syntax in its name is made"
else fail "safety/plot_odd_name" "exit $rc, no PNG ($(tail -3 "$T/plot.log"))"; fi
n=$(markers)
[ "$n" -eq 0 ] && pass "safety/plot_no_command: no command in the deck name ran" \
    || fail "safety/plot_no_command" "$n marker files: $(ls "$T/w")"
cp "$SRC/data/pendulum.dat" "$T/w/pendulum.dat"
(cd "$T/w" && "$BIN/treetops" --plot pendulum.dat -o "$name-o" > "$T/plot2.log" 2>&1)
if is_png "$T/w/$name-o.png" && [ "$(markers)" -eq 0 ]; then pass "safety/plot_odd_prefix: -o PREFIX with shell syntax: plot made, no command ran"
else fail "safety/plot_odd_prefix" "$(ls "$T/w"; tail -3 "$T/plot2.log")"; fi

# a PREFIX that starts with '-' reaches treeplot as a file name
(cd "$T/w" && "$BIN/treetops" --plot pendulum.dat -o "-dash" > "$T/plot3.log" 2>&1)
is_png "$T/w/-dash.png" && pass "safety/plot_dash_prefix: -o -dash plots into -dash.png" \
    || fail "safety/plot_dash_prefix" "$(tail -2 "$T/plot3.log")"

# 2. treeplot: column names and a title with backquotes, $( ), @ macros,
# system(), quotes; a newline in the title. Plot made, no marker.
if command -v gnuplot > /dev/null; then
    printf 'TIME,A`touch marker4`,B$(touch marker5),C'"'"'q'"'"',D"dq"@GPVAL_TERM,E'"'"'.system("touch marker6").'"'"'\n0,1,2,3,4,5\n1,2,3,4,5,6\n' > "$T/w/odd.csv"
    title=$'T `touch marker7` \' " @GPVAL_TERM\n2nd line `touch marker8` \'.system("touch marker9").\''
    for ext in png svg; do
        (cd "$T/w" && "$BIN/treeplot" odd.csv ALL --title "$title" -o "odd.$ext" > "$T/tp.log" 2>&1)
        rc=$?
        if [ "$rc" -eq 0 ] && [ -s "$T/w/odd.$ext" ]; then pass "safety/treeplot_odd_labels_$ext: plotted"
        else fail "safety/treeplot_odd_labels_$ext" "exit $rc: $(head -5 "$T/tp.log")"; fi
    done
    n=$(markers)
    [ "$n" -eq 0 ] && pass "safety/treeplot_no_command: no command in the column names or title ran" \
        || fail "safety/treeplot_no_command" "$n marker files: $(ls "$T/w")"
    # the labels are drawn as they are written (the SVG holds the text)
    grep -q 'touch marker7' "$T/w/odd.svg" && grep -q '2nd line' "$T/w/odd.svg" && grep -q 'touch marker4' "$T/w/odd.svg" \
        && pass "safety/treeplot_labels_literal: the title's two lines and the column name appear literally" \
        || fail "safety/treeplot_labels_literal" "the SVG lacks the literal labels"
else
    echo "NOTE gnuplot is not installed: the treeplot label checks are skipped"
fi

# 4. Symlinks planted at the old temporary names (NAME.tmp.<pid>, the pid
# being that of the program: bash -c … exec keeps it) are left alone and
# their target is not written.
mkdir -p "$T/s"
printf 'keep\n' > "$T/s/victim"
cp "$SRC/data/pendulum.dat" "$T/s/deck.dat"
(cd "$T/s" && bash -c 'for f in p.csv p.out p.png; do ln -s victim "$f.tmp.$$"; done; exec "$0" --plot deck.dat -o p' "$BIN/treetops" > "$T/s.log" 2>&1)
rc=$?
links=$(find "$T/s" -maxdepth 1 -type l -lname victim | wc -l)
if [ "$rc" -eq 0 ] && [ "$(cat "$T/s/victim")" = "keep" ] && [ "$links" -eq 3 ] && [ -s "$T/s/p.csv" ] && [ -s "$T/s/p.out" ]; then
    pass "safety/treetops_planted_symlinks: the run wrote its outputs; the planted symlinks and their target are untouched"
else
    fail "safety/treetops_planted_symlinks" "exit $rc, victim '$(head -c 40 "$T/s/victim")', $links links left ($(tail -2 "$T/s.log"))"
fi
(cd "$T/s" && bash -c 'ln -s victim "q.txt.tmp.$$"; ln -s victim "q.png.tmp.$$"; exec "$0" p.csv ALL -o q.txt' "$BIN/treeplot" > "$T/s2.log" 2>&1)
(cd "$T/s" && bash -c 'ln -s victim "r.png.tmp.$$"; exec "$0" p.csv ALL -o r.png' "$BIN/treeplot" > "$T/s3.log" 2>&1)
if [ "$(cat "$T/s/victim")" = "keep" ] && [ -s "$T/s/q.txt" ] && [ "$(find "$T/s" -maxdepth 1 -type l | wc -l)" -eq 6 ] && [ -s "$T/s/r.png" ]; then
    pass "safety/treeplot_planted_symlinks: treeplot wrote its picture and left the planted symlinks and their target alone"
else
    fail "safety/treeplot_planted_symlinks" "victim '$(head -c 40 "$T/s/victim")' ($(cat "$T/s2.log" "$T/s3.log" | tail -3))"
fi
# the replacement keeps the permission bits of the file it replaces
chmod 640 "$T/s/p.csv"
(cd "$T/s" && "$BIN/treetops" deck.dat -o p > /dev/null 2>&1)
[ "$(stat -c %a "$T/s/p.csv")" = 640 ] && pass "safety/keeps_mode: a rewritten p.csv keeps its mode 640" \
    || fail "safety/keeps_mode" "mode $(stat -c %a "$T/s/p.csv")"
left=$(find "$T/s" "$T/w" -name '*.tmp*' -type f | wc -l)
[ "$left" -eq 0 ] && pass "safety/no_temporaries_left: no temporary file is left behind" \
    || fail "safety/no_temporaries_left" "$(find "$T/s" "$T/w" -name '*.tmp*' -type f)"
