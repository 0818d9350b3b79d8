# awk -f same_cards.awk A B: exit 0 when decks A and B hold the same lines and
# cards, fixed or free-field form alike, their numbers equal to 1e-7 relative
# (treeset writes a beam's NODE, MODE and SHAPE values rounded to fit the
# fixed format; treeflx writes them in shortest round-trip form). Comments and
# blank lines must be equal as text. Prints the first difference.
function trim(s) { sub(/^[ \t]+/, "", s); sub(/[ \t]+$/, "", s); return s }
function isnum(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
# The fields of one physical line, appended to card n of file f.
function addfields(f, n, line, cont,    rest, parts, k, m) {
    if (index(line, ",") > 0) {
        rest = cont ? substr(line, index(line, ",") + 1) : line
        m = split(rest, parts, ",")
        for (k = 1; k <= m; ++k) if (!(cont == 0 && k == 1)) field[f, n, ++nf[f, n]] = trim(parts[k])
        if (!cont) name[f, n] = trim(parts[1])
    } else {
        if (!cont) name[f, n] = trim(substr(line, 1, 8))
        for (k = 9; k <= length(line); k += 12) field[f, n, ++nf[f, n]] = trim(substr(line, k, 12))
    }
}
{
    f = (FILENAME == ARGV[1]) ? 1 : 2
    if ($0 ~ /^\+/) { addfields(f, cards[f], $0, 1); next }
    ++cards[f]
    nf[f, cards[f]] = 0
    if ($0 ~ /^\$/ || trim($0) == "" || $0 ~ /^(TITLE|INCLUDE|USERLIB)/) { name[f, cards[f]] = $0; next }
    addfields(f, cards[f], $0, 0)
}
function drop(f, n) { while (nf[f, n] > 0 && field[f, n, nf[f, n]] == "") --nf[f, n] }
END {
    if (cards[1] != cards[2]) { print "card counts " cards[1] " and " cards[2]; exit 1 }
    for (n = 1; n <= cards[1]; ++n) {
        drop(1, n); drop(2, n)
        if (name[1, n] != name[2, n] || nf[1, n] != nf[2, n]) { print "card " n ": " name[1, n] " / " name[2, n]; exit 1 }
        for (k = 1; k <= nf[1, n]; ++k) {
            a = field[1, n, k]; b = field[2, n, k]
            if (isnum(a) && isnum(b)) {
                d = a - b; if (d < 0) d = -d
                s = (a < 0 ? -a : a); t = (b < 0 ? -b : b); if (t > s) s = t
                if (d > 1e-7 * s + 1e-300) { print "card " n " (" name[1, n] ") field " k ": " a " / " b; exit 1 }
            } else if (a != b) { print "card " n " (" name[1, n] ") field " k ": " a " / " b; exit 1 }
        }
    }
}
