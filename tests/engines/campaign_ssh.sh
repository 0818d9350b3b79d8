#!/usr/bin/env bash
# treetops campaign run --sshlogin across two "hosts": two sshd started by this
# test on 127.0.0.1 (its own host key, ports and authorized key, loopback only);
# the campaign folder is shared (the same path on every host). Every case ok,
# both hosts ran cases, and the results equal a local run's.
# Prints PASS/FAIL lines. TT_BIN (default build/) holds treetops.
set -u
cd "$(dirname "$0")/../.."
BIN=${TT_BIN:-$PWD/build}
TT="$BIN/treetops"
T=$(mktemp -d "${TMPDIR:-/tmp}/campaign_ssh.XXXXXX")
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
pass() { echo "PASS campaign_ssh/$1: $2"; }
fail() { echo "FAIL campaign_ssh/$1: $2"; }
check() { local name=$1 what=$2; shift 2; if "$@"; then pass "$name" "$what"; else fail "$name" "$what"; fi; }
SSHD=$(command -v sshd || echo /usr/sbin/sshd)
for need in "$SSHD" ssh ssh-keygen parallel; do
    command -v "$need" > /dev/null || { fail setup "$need is not installed (bash .ci/deps.sh installs openssh-server, openssh-client and parallel)"; exit 0; }
done

ssh-keygen -q -t ed25519 -N '' -f "$T/host_key"
ssh-keygen -q -t ed25519 -N '' -f "$T/client_key"
cp "$T/client_key.pub" "$T/authorized_keys"
chmod 600 "$T/authorized_keys"
[ -d /run/sshd ] || mkdir -p /run/sshd   # sshd's privilege-separation folder
base=$((20000 + $$ % 20000))
ports=()
for k in 0 1; do
    port=$((base + k))
    cat > "$T/sshd_$k.conf" <<EOF
ListenAddress 127.0.0.1
Port $port
HostKey $T/host_key
AuthorizedKeysFile $T/authorized_keys
PidFile $T/sshd_$k.pid
PasswordAuthentication no
KbdInteractiveAuthentication no
PubkeyAuthentication yes
PermitRootLogin prohibit-password
StrictModes no
UsePAM no
EOF
    "$SSHD" -D -e -f "$T/sshd_$k.conf" 2> "$T/sshd_$k.log" &
    PIDS+=($!)
    ports+=("$port")
done
SSH_OPTS="-i $T/client_key -o IdentitiesOnly=yes -o BatchMode=yes -o StrictHostKeyChecking=no -o UserKnownHostsFile=/dev/null -o LogLevel=ERROR"
up=0
for i in $(seq 1 100); do
    up=0
    for port in "${ports[@]}"; do ssh $SSH_OPTS -p "$port" 127.0.0.1 true 2> /dev/null && up=$((up + 1)); done
    [ $up -eq 2 ] && break
    sleep 0.1
done
check setup "two sshd answer on 127.0.0.1:${ports[0]} and :${ports[1]}" [ $up -eq 2 ]
[ $up -eq 2 ] || { cat "$T"/sshd_*.log; exit 0; }

cp data/pendulum.dat "$T/pendulum.dat"
cat > "$T/mc.dat" <<'EOF'
INCLUDE pendulum.dat
CAMPAIGN 7           20
VARY    Q0          HINIT       1/1         Q0          NORMAL      0.5
+       0.05
EOF
"$TT" campaign generate "$T/mc.dat" -o "$T/remote" > /dev/null 2>&1
"$TT" campaign generate "$T/mc.dat" -o "$T/local" > /dev/null 2>&1
"$TT" campaign run "$T/local" --jobs 2 > /dev/null 2>&1
"$TT" campaign run "$T/remote" --jobs 1 \
    --sshlogin "1/ssh $SSH_OPTS -p ${ports[0]} 127.0.0.1" --sshlogin "1/ssh $SSH_OPTS -p ${ports[1]} 127.0.0.1" > "$T/run.out" 2>&1
check run "run --sshlogin x2 exits 0" [ $? -eq 0 ]
check run "status: 20 ok" grep -q "20 runs: 20 ok" "$T/run.out"
hosts=$(awk -F'\t' 'NR > 1 { print $2 }' "$T/remote/joblog.txt" | sort -u | wc -l)
check run "both hosts ran cases (joblog hosts: $hosts)" [ "$hosts" -eq 2 ]
same=1
for d in "$T"/local/runs/*; do cmp -s "$d/out/case.csv" "$T/remote/runs/$(basename "$d")/out/case.csv" || same=0; done
check run "every case's .csv equals the local run's" [ $same -eq 1 ]
