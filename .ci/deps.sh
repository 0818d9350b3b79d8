#!/usr/bin/env bash
# Installs the Debian packages Treetops needs when some are missing (as root),
# or prints the one apt-get line to run (otherwise).
set -u
need=(g++ make pkg-config libeigen3-dev libgsl-dev libfmt-dev libncurses-dev doctest-dev tmux gnuplot-nox
      parallel openssh-server openssh-client slurm-wlm munge time)   # the last line: campaign executors (make test-engines, make bench-campaign)
missing=()
for p in "${need[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
    echo "Treetops needs these Debian packages; run as root:" >&2
    echo "  apt-get install -y ${missing[*]}" >&2
    exit 1
fi
echo "installing: ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >/dev/null || true
apt-get install -y -qq "${missing[@]}" >/dev/null
