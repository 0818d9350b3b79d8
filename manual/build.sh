#!/usr/bin/env bash
# make manual: renders the user manual as HTML into build/manual/ —
# one page per manual/*.md (with pandoc) and one per man page (with groff).
# Installs pandoc when it is missing and we are root; otherwise prints the
# install line and exits 1.
set -eu
cd "$(dirname "$0")/.."
out=build/manual

if ! command -v pandoc >/dev/null 2>&1; then
    if [ "$(id -u)" -eq 0 ]; then
        echo "installing: pandoc" >&2
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq >/dev/null || true
        apt-get install -y -qq pandoc >/dev/null
    else
        echo "make manual needs pandoc; run as root:" >&2
        echo "  apt-get install -y pandoc" >&2
        exit 1
    fi
fi

mkdir -p "$out" "$out/man" "$out/img"

# The gallery pictures (manual/img/make.sh makes them), next to the pages.
for png in manual/img/*.png; do
    [ -e "$png" ] && cp "$png" "$out/img/"
done

# Links between chapters point at .md files (so they work when browsing the
# sources); in HTML they must point at the rendered pages.
fix_links() {
    sed -E -e 's/(href="[^":#]*)\.md(["#])/\1.html\2/g' \
           -e 's/(href="man\/[a-z-]+\.1)"/\1.html"/g' \
           -e 's/href="\.\.\/README\.html/href="README.html/g'
}

css="$out/manual.css"
cat > "$css" <<'CSS'
body { max-width: 60em; margin: 2em auto; padding: 0 1em; font-family: sans-serif; line-height: 1.4; }
pre, code { font-family: monospace; }
pre { background: #f4f4f4; padding: 0.5em; overflow-x: auto; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; vertical-align: top; }
th { background: #eee; }
CSS

n=0
for md in manual/*.md; do
    [ -e "$md" ] || continue
    name=$(basename "$md" .md)
    title=$(grep -m1 '^# ' "$md" | sed 's/^# //')
    [ -n "$title" ] || title=$name
    pandoc -f gfm -t html5 -s --metadata pagetitle="Treetops: $title" \
        --css manual.css "$md" | fix_links > "$out/$name.html"
    n=$((n + 1))
done

# The README, as the manual's front page for the build and the first run.
pandoc -f gfm -t html5 -s --metadata pagetitle="Treetops: README" \
    --css manual.css README.md | fix_links \
    | sed -E -e 's/href="manual\//href="/g' \
    > "$out/README.html"

m=0
for page in manual/man/*.1; do
    [ -e "$page" ] || continue
    name=$(basename "$page")
    if groff -man -Thtml "$page" > "$out/man/$name.html.tmp" 2>/dev/null; then
        mv "$out/man/$name.html.tmp" "$out/man/$name.html"
    elif man -Thtml -l "$page" > "$out/man/$name.html.tmp" 2>/dev/null; then
        mv "$out/man/$name.html.tmp" "$out/man/$name.html"
    else
        rm -f "$out/man/$name.html.tmp"
        echo "warning: cannot render $page to HTML (install groff)" >&2
        continue
    fi
    m=$((m + 1))
done

echo "manual: $n pages and $m man pages in $out/ (start at $out/index.html)"
