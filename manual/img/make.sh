#!/usr/bin/env bash
# Remakes the gallery pictures manual/img/<deck>.png: runs each sample deck of
# data/ with build/treetops into a temporary folder and plots the columns named
# below with build/treeplot (PNG through gnuplot). When pngquant (Debian
# package pngquant) is installed, each picture is then reduced to a 256-colour
# palette, which keeps it near 50 kB and looks the same; without it the
# pictures are written as treeplot makes them (two to three times larger).
# Usage, from the top of the source tree after `make all`:
#   bash manual/img/make.sh
set -eu
cd "$(dirname "$0")/../.."
BIN=${BUILD:-build}
IMG=manual/img
T=$(mktemp -d "${TMPDIR:-/tmp}/manual-img.XXXXXX")
trap 'rm -rf "$T"' EXIT

# picture DECK NAME...: run data/DECK.dat, plot NAME... into $IMG/DECK.png
picture() {
    local deck=$1; shift
    "$BIN/treetops" "data/$deck.dat" -o "$T/$deck" 2> "$T/$deck.log" || { cat "$T/$deck.log" >&2; exit 1; }
    "$BIN/treeplot" "$T/$deck.csv" "$@" -o "$T/$deck.png" > /dev/null 2>&1
    shrink "$T/$deck.png" "$IMG/$deck.png"
}

shrink() {
    if command -v pngquant > /dev/null 2>&1; then
        pngquant --force --speed 1 --output "$2" "$1"
    else
        cp "$1" "$2"
    fi
    echo "$2: $(wc -c < "$2") bytes"
}

# Rigid-body gallery (manual/gallery.md)
picture pendulum H1.Q1
picture double_pendulum H1.Q1 H2.Q1
picture spacecraft B1.WX B1.WY B1.WZ
picture robot_arm H1.Q1 H2.Q1 H3.Q1 H4.Q1 H4.Q2 H1.F1
picture spring_mechanism H1.Q1 H2.Q1
# The top: its tilt and azimuth, computed from B1.E0-E3 as tests/cases/samples.sh
# does (axis z_b = C_N,b (0,0,1); tilt acos(z_b·z); azimuth atan2(x, -y), unwrapped).
"$BIN/treetops" data/spinning_top.dat -o "$T/spinning_top" 2> /dev/null
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; print "TIME,TILT,AZIMUTH"; next }
    /^#/ { next }
    { e0 = $c["B1.E0"]; e1 = $c["B1.E1"]; e2 = $c["B1.E2"]; e3 = $c["B1.E3"]
      x = 2 * (e1 * e3 + e0 * e2); y = 2 * (e2 * e3 - e0 * e1); z = e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3
      tilt = atan2(sqrt(x * x + y * y), z); az = atan2(x, -y)
      if (NR > 2) { while (az - last > 3.141592653589793) az -= 6.283185307179586
                    while (az - last < -3.141592653589793) az += 6.283185307179586 }
      last = az; printf "%s,%.12g,%.12g\n", $1, tilt, az }' "$T/spinning_top.csv" > "$T/top_axis.csv"
"$BIN/treeplot" "$T/top_axis.csv" TILT AZIMUTH -o "$T/spinning_top.png" \
    --title "Heavy symmetric top in steady precession: axis tilt and azimuth [rad]" > /dev/null 2>&1
shrink "$T/spinning_top.png" "$IMG/spinning_top.png"

# Control gallery (manual/gallery-control.md)
picture attitude_control B1.WX B1.WY B1.WZ A1 A2 A3
picture pointing_system H2.Q1 H2.Q2 E1.1 E1.2
picture user_controller H1.Q1 U1.1 A1
picture jet_limit_cycle H1.Q1 H1.U1 S2

# Flexible-body gallery (manual/gallery-flex.md)
picture flexible_arm H1.Q1 E2.1 N2.7.Z
picture beam_on_hub H1.U1 H1.F1 E2.1 E2.3
picture solar_array_spacecraft B1.WX B1.WY B1.WZ E2.1 E2.2

# Geometric stiffness (manual/geometric-stiffness.md): the conventional run
# diverges and stops with exit 1, keeping its rows.
picture spinup_beam S1 H1.U1
"$BIN/treetops" data/spinup_beam_conventional.dat -o "$T/conv" 2> /dev/null || true
"$BIN/treeplot" "$T/conv.csv" S1 H1.U1 -o "$T/conv.png" > /dev/null 2>&1
shrink "$T/conv.png" "$IMG/spinup_beam_conventional.png"

# Campaigns (manual/campaigns.md): the Monte Carlo's overlay of S4 and its
# scatter of S4.MAX against IXX, from treetops campaign summary --plot.
"$BIN/treetops" campaign generate data/campaigns/attitude_monte_carlo.dat -o "$T/mc" 2> /dev/null
"$BIN/treetops" campaign run "$T/mc" > /dev/null 2>&1
"$BIN/treetops" campaign summary "$T/mc" --output S4 --require "S4.MAX<0.08" --plot > /dev/null 2>&1
shrink "$T/mc/plots/S4.png" "$IMG/campaign_s4_overlay.png"
shrink "$T/mc/plots/S4.MAX.vs.IXX.png" "$IMG/campaign_s4max_vs_ixx.png"
