#!/usr/bin/env bash
# A real single-node SLURM for tests: bring it up, run a command against it, tear it down.
#
#   tests/slurm/single_node.sh COMMAND [ARG...]      (make test-slurm runs the SLURM test)
#
# As root, installs Debian's slurmctld, slurmd, slurm-client and munge if they are missing
# (apt-get, services are not started by the install), writes a minimal slurm.conf for this
# machine (host name, CPUs and memory read from it; one partition; no accounting) into a
# temporary directory (linked from /etc/slurm/slurm.conf for the run, where srun inside a job
# looks for it; skipped if that file exists already), starts a private munged (own key and
# socket), slurmctld and slurmd, waits until the node is idle, then runs COMMAND with
#   SLURM_CONF, CABLEFK_SLURM=1, CABLEFK_SLURM_PARTITION, CABLEFK_SLURM_ACCOUNT
# in its environment. Whatever happens (trap on EXIT, INT, TERM), it cancels the cluster's
# jobs and stops exactly the daemons it started, by their process ids.
# Exits with COMMAND's status; exits 0 printing "SKIPPED: <why>" where it cannot run
# (not root, SLURM missing and no apt-get, install failed, another SLURM already running).
set -uo pipefail

PACKAGES=(slurmctld slurmd slurm-client munge)
TOOLS=(slurmctld slurmd munged sbatch squeue scancel sinfo scontrol)
PARTITION=${CABLEFK_SLURM_PARTITION:-cablefk}
ACCOUNT=${CABLEFK_SLURM_ACCOUNT:-cablefk}
CTLD_PORT=${CABLEFK_SLURMCTLD_PORT:-6817}
SLURMD_PORT=${CABLEFK_SLURMD_PORT:-6818}

log() { echo "[slurm-single-node] $*" >&2; }
skip() { echo "test-slurm SKIPPED: $*"; exit 0; }

[ $# -ge 1 ] || { echo "usage: $0 COMMAND [ARG...]" >&2; exit 2; }
[ "$(id -u)" = 0 ] || skip "not root (slurmd must run as root to start jobs; run as root)"

missing_tools() {
    local t out=()
    for t in "${TOOLS[@]}"; do command -v "$t" >/dev/null 2>&1 || out+=("$t"); done
    echo "${out[*]}"
}

if [ -n "$(missing_tools)" ]; then
    command -v apt-get >/dev/null 2>&1 || skip "SLURM not installed ($(missing_tools)) and no apt-get"
    log "installing ${PACKAGES[*]} (missing: $(missing_tools))"
    # Keep the packages' init scripts from starting system daemons we would not own.
    own_policy=""
    if [ ! -e /usr/sbin/policy-rc.d ]; then
        printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d && chmod 755 /usr/sbin/policy-rc.d
        own_policy=/usr/sbin/policy-rc.d
    fi
    install() {
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
            "${PACKAGES[@]}" > /tmp/cablefk-slurm-apt.log 2>&1
    }
    install || { apt-get update -q > /tmp/cablefk-slurm-apt.log 2>&1 && install; }
    status=$?
    [ -n "$own_policy" ] && rm -f "$own_policy"
    if [ $status != 0 ]; then
        tail -5 /tmp/cablefk-slurm-apt.log >&2
        skip "apt-get install ${PACKAGES[*]} failed (log: /tmp/cablefk-slurm-apt.log)"
    fi
    [ -z "$(missing_tools)" ] || skip "still missing after install: $(missing_tools)"
fi

for d in slurmctld slurmd; do
    if pgrep -x "$d" >/dev/null; then
        skip "a $d is already running here (pid $(pgrep -d " " -x "$d")); not ours to touch"
    fi
done

# The plugin's job step runs srun with SLURM_* dropped from its environment (SLURM_CONF too),
# so srun inside a job reads the compiled-in default path: ours is linked there for the run.
SYSCONF=/etc/slurm/slurm.conf
if [ -e "$SYSCONF" ] || [ -L "$SYSCONF" ]; then
    skip "$SYSCONF exists (another SLURM set-up); not ours to replace"
fi

HOST=$(hostname -s)
CPUS=$(nproc)
# RealMemory as slurmd measures it (MB), so the node is not drained for "low memory".
MEM=$(slurmd -C 2>/dev/null | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -1)
[ -n "$MEM" ] || MEM=$(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo)

T=$(mktemp -d /tmp/cablefk-slurm.XXXXXX)
chmod 711 "$T"
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log"
chmod 711 "$T/munge"   # munged wants the socket directory searchable
PIDS=()          # daemons we started, in start order
NAMES=()

cleanup() {
    local rc=$? i pid left
    trap - EXIT INT TERM
    if [ -n "$(squeue -h -o %i 2>/dev/null)" ]; then
        log "cancelling leftover jobs: $(squeue -h -o %i | tr '\n' ' ')"
        scancel --full --quiet $(squeue -h -o %i) 2>/dev/null
        for _ in $(seq 60); do [ -z "$(squeue -h -t running,completing -o %i 2>/dev/null)" ] && break; sleep 0.5; done
    fi
    # Job steps (slurmstepd) outlive their job by a moment.
    for _ in $(seq 75); do pgrep -x slurmstepd >/dev/null || break; sleep 0.2; done
    # Stop in reverse start order: slurmd, slurmctld, munged.
    for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
        pid=${PIDS[i]}
        kill -0 "$pid" 2>/dev/null || continue
        kill -TERM "$pid" 2>/dev/null
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
        if kill -0 "$pid" 2>/dev/null; then
            log "${NAMES[i]} (pid $pid) ignored SIGTERM; SIGKILL"
            kill -KILL "$pid" 2>/dev/null
        fi
        wait "$pid" 2>/dev/null
    done
    left=""
    for ((i = 0; i < ${#PIDS[@]}; i++)); do
        kill -0 "${PIDS[i]}" 2>/dev/null && left+=" ${NAMES[i]}:${PIDS[i]}"
    done
    # No SLURM daemon ran here before (checked at start), so none may be left now, nor a job
    # step slurmd started (munged: ours by pid only; a system one may run beside it).
    for d in slurmctld slurmd slurmstepd; do
        pgrep -x "$d" >/dev/null && left+=" $d:$(pgrep -d, -x "$d")"
    done
    if [ -n "$left" ]; then
        log "still running:$left"
        [ $rc = 0 ] && rc=1
    else
        log "stopped ${NAMES[*]:-nothing} (pids ${PIDS[*]:-none})"
    fi
    if [ $rc != 0 ] && [ -d "$T/log" ]; then
        for f in "$T"/log/*.log; do [ -f "$f" ] && { log "--- tail of $f"; tail -20 "$f" >&2; }; done
    fi
    if [ -L "$SYSCONF" ] && [ "$(readlink "$SYSCONF")" = "$T/slurm.conf" ]; then
        rm -f "$SYSCONF"
    fi
    [ -n "${CABLEFK_SLURM_KEEP:-}" ] && log "kept $T" || rm -rf "$T"
    exit $rc
}
CHILD=""
on_signal() {  # forward to COMMAND, let it finish its own clean-up, then ours (EXIT trap)
    [ -n "$CHILD" ] && kill -TERM "$CHILD" 2>/dev/null && wait "$CHILD" 2>/dev/null
    exit "$1"
}
trap cleanup EXIT
trap 'on_signal 130' INT
trap 'on_signal 143' TERM

start() {  # start NAME CMD... : a daemon in the foreground of a background job, pid recorded
    local name=$1; shift
    "$@" > "$T/log/$name.out" 2>&1 &
    PIDS+=($!); NAMES+=("$name")
}

# munge: a private daemon, key and socket, so a system munged (if any) is left alone.
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
SOCKET=$T/munge/munge.socket
start munged munged --foreground --force --socket="$SOCKET" --key-file="$T/munge/munge.key" \
    --pid-file="$T/munge/munged.pid" --log-file="$T/log/munged.log" --seed-file="$T/munge/seed"
for _ in $(seq 50); do [ -S "$SOCKET" ] && break; sleep 0.1; done
[ -S "$SOCKET" ] || { log "munged did not create $SOCKET"; exit 1; }

CONF=$T/slurm.conf
cat > "$CONF" <<EOF
# Written by tests/slurm/single_node.sh for $HOST: one node, one partition, no accounting.
ClusterName=cablefk
SlurmctldHost=$HOST
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
SlurmdParameters=config_overrides
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
ReturnToService=2
# Finished jobs stay visible to squeue for 5 minutes (the SLURM default, written out: the
# profile's slurm-status-command squeue relies on it).
MinJobAge=300
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$HOST CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=$PARTITION Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$CONF
mkdir -p "$(dirname "$SYSCONF")" && ln -s "$CONF" "$SYSCONF" || { log "cannot link $SYSCONF"; exit 1; }
VERSION=$(sinfo --version 2>/dev/null)

start slurmctld slurmctld -D -i -f "$CONF"
start slurmd slurmd -D -f "$CONF" -N "$HOST"

log "$VERSION on $HOST: $CPUS CPUs, RealMemory=$MEM MB, partition $PARTITION, in $T"
state=""
for _ in $(seq 120); do
    for ((i = 0; i < ${#PIDS[@]}; i++)); do
        kill -0 "${PIDS[i]}" 2>/dev/null || { log "${NAMES[i]} exited early"; tail -20 "$T/log/${NAMES[i]}.out" >&2; exit 1; }
    done
    state=$(sinfo -h -n "$HOST" -o %t 2>/dev/null | head -1)
    [ "$state" = idle ] && break
    sleep 0.5
done
[ "$state" = idle ] || { log "node $HOST not idle after 60 s (state: '${state}')"; exit 1; }
log "node $HOST idle; running: $*"

export CABLEFK_SLURM=1 CABLEFK_SLURM_PARTITION=$PARTITION CABLEFK_SLURM_ACCOUNT=$ACCOUNT
export CABLEFK_SLURM_VERSION=$VERSION
# In the background, so that a signal to this script is handled at once (traps wait for a
# foreground command to end).
"$@" &
CHILD=$!
wait "$CHILD"
