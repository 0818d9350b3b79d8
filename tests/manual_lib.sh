# Helpers for the tests that compare the numbers and outputs quoted in the
# manual's pages with the programs' output (tests/cases/manual_*.sh source it;
# it is not a test itself). Every helper prints one PASS or FAIL line.
#
#   quoted ID PAGE PHRASE NUM GOT [TOL]
#       PHRASE (a piece of PAGE's text; blanks, line breaks, ** and ` do not
#       matter, and − is -) is on the page, NUM is written in PHRASE, and GOT
#       (the program's value or a reference) equals NUM within TOL (absolute;
#       default: NUM is GOT rounded, half a unit of NUM's last digit).
#   same_block ID EXPECTED ACTUAL [RTOL]
#       the two files have the same lines; numbers (also inside words such as
#       t=9.17 or x,y,z rows of a .csv) may differ by RTOL relative (default 0:
#       equal as written) or 1e-300 absolute.
#   page_block PAGE MARKER [all]  the lines of PAGE after the line equal to
#       MARKER up to the end of its code block, a blank line (not with "all")
#       or the next "$ " command.
#   col CSV NAME                column number of NAME in CSV.
#   stat CSV NAME KIND [T0 T1]  max, min, argmax, argmin (times), first, last,
#       mean or at=T (value at the row nearest T), over rows with T0 <= t <= T1.
#   freq CSV NAME [T0]          mean frequency from the upward crossings of the
#       column's mean after T0 (linear interpolation between rows).

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }

_flat() { tr '\n' ' ' | sed -e 's/−/-/g' -e 's/\*\*//g' -e 's/`//g' | tr -s ' '; }

quoted() {
    local id=$1 page=$2 phrase num=$4 got=$5 tol=${6:-}
    phrase=$(printf '%s' "$3" | _flat)
    if ! _flat < "$page" | grep -qF -- "$phrase"; then fail "$id" "not on $page: \"$phrase\""; return; fi
    local n; n=$(printf '%s' "$num" | sed 's/−/-/g')
    case "$phrase" in *"$n"*) ;; *) fail "$id" "$n is not in \"$phrase\""; return ;; esac
    if [ -z "$tol" ]; then
        tol=$(awk -v n="$n" 'BEGIN { m = n; sub(/[eE].*/, "", m); e = (n ~ /[eE]/) ? substr(n, index(tolower(n), "e") + 1) + 0 : 0
            d = index(m, ".") ? length(m) - index(m, ".") : 0; printf "%.17g", 0.5 * 10 ^ (e - d) * (1 + 1e-9) }')
    fi
    if awk -v g="$got" -v n="$n" -v t="$tol" 'BEGIN { d = g - n; if (d < 0) d = -d; exit !(g != "" && d <= t) }'; then
        pass "$id ($n)"
    else fail "$id" "page says $n, got $got (tolerance $tol)"; fi
}

same_block() {
    local id=$1 exp=$2 act=$3 rtol=${4:-0} out
    if [ ! -s "$exp" ]; then fail "$id" "no expected lines (page block not found)"; return; fi
    out=$(awk -v rtol="$rtol" '
        function num(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
        function same(a, b,   n, m, i, x, y, d) {
            if (a == b) return 1
            n = split(a, x, /[ ,=()|]+/); m = split(b, y, /[ ,=()|]+/)
            if (n != m || rtol == 0) return 0
            for (i = 1; i <= n; ++i) {
                if (x[i] == y[i]) continue
                if (!num(x[i]) || !num(y[i])) return 0
                d = x[i] - y[i]; if (d < 0) d = -d
                if (d > rtol * ((x[i] < 0 ? -x[i] : x[i]) + (y[i] < 0 ? -y[i] : y[i])) / 2 && d > 1e-300) return 0
            }
            return 1 }
        NR == FNR { e[++ne] = $0; next }
        { a[++na] = $0 }
        END { if (ne != na) { printf "%d lines on the page, %d from the program\n", ne, na; exit }
              for (i = 1; i <= ne; ++i) if (!same(e[i], a[i])) { printf "line %d: page \"%s\", program \"%s\"\n", i, e[i], a[i]; exit } }' "$exp" "$act")
    if [ -z "$out" ]; then pass "$id ($(wc -l < "$exp") lines)"; else fail "$id" "$out"; fi
}

page_block() {
    awk -v m="$2" -v all="${3:-}" '/^[ ]*(```|~~~)/ { if (on) exit; fence = !fence; next }
        on { if (($0 == "" && all == "") || /^\$ / || /^== /) exit; print; next }
        fence && $0 == m { on = 1 }' "$1"
}

col() { head -1 "$1" | tr ',' '\n' | grep -nxF -- "$2" | cut -d: -f1; }

stat() {
    local c; c=$(col "$1" "$2")
    awk -F, -v c="$c" -v kind="$3" -v lo="${4:--1e300}" -v hi="${5:-1e300}" '
        NR == 1 || /^#/ { next }
        $1 + 0 >= lo + 0 && $1 + 0 <= hi + 0 {
            v = $c + 0; t = $1 + 0; n++
            if (n == 1 || v > mx) { mx = v; tmx = t }
            if (n == 1 || v < mn) { mn = v; tmn = t }
            if (n == 1) first = v; last = v; s += v
            if (kind ~ /^at=/) { d = t - substr(kind, 4); if (d < 0) d = -d; if (n == 1 || d < bd) { bd = d; at = v } } }
        END { if (kind == "max") r = mx; else if (kind == "min") r = mn; else if (kind == "argmax") r = tmx
              else if (kind == "argmin") r = tmn; else if (kind == "first") r = first; else if (kind == "last") r = last
              else if (kind == "mean") r = s / n; else r = at
              printf "%.12g\n", r }' "$1"
}

freq() {
    local c; c=$(col "$1" "$2")
    awk -F, -v c="$c" -v t0="${3:-0}" 'NR > 1 && !/^#/ && $1 >= t0 { t[++n] = $1; v[n] = $c; s += $c }
        END { m = s / n; k = 0
              for (i = 2; i <= n; ++i) if (v[i-1] < m && v[i] >= m) {
                  x = t[i-1] + (m - v[i-1]) * (t[i] - t[i-1]) / (v[i] - v[i-1]); if (!k++) a = x; b = x }
              printf "%.10g\n", (k > 1) ? (k - 1) / (b - a) : 0 }' "$1"
}

# fenced_block PAGE TEXT: the code block of PAGE that has a line containing TEXT.
fenced_block() {
    awk -v m="$2" '/^[ ]*(```|~~~)/ { if (fence) { if (hit) { printf "%s", buf; exit } buf = ""; fence = 0 } else fence = 1; next }
        fence { buf = buf $0 "\n"; if (index($0, m)) hit = 1 }' "$1"
}
# block_after PAGE TEXT: the first code block after the first prose line containing TEXT.
block_after() {
    awk -v m="$2" '/^[ ]*(```|~~~)/ { if (fence) { if (seen) exit; fence = 0 } else { fence = 1; if (seen) on = 1 } next }
        on { print; next } !fence && index($0, m) { seen = 1 }' "$1"
}
# page_command PAGE FIRSTLINE: the shell command of a code block that starts
# with the line "$ FIRSTLINE…", with its continuation lines (indented, up to the
# first line that is not indented), without the "$ ".
page_command() {
    awk -v m="$2" '/^[ ]*(```|~~~)/ { if (on) exit; fence = !fence; next }
        on { if (/^[ ]+/) { print; next } exit }
        fence && index($0, "$ " m) == 1 { on = 1; print substr($0, 3) }' "$1"
}
