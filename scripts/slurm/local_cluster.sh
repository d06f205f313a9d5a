#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, for the tests of the Slurm executor and for
# trying the executor on a workstation. Needs root (it installs packages and runs slurmd).
#
#     scripts/slurm/local_cluster.sh start    # install if missing, configure, start, wait until idle
#     scripts/slurm/local_cluster.sh status   # which daemons run, the node, the queue; exit 3 if not all run
#     scripts/slurm/local_cluster.sh env      # the line to `export` for sbatch, squeue, scontrol, ...
#     scripts/slurm/local_cluster.sh stop     # cancel the queue, stop the daemons `start` started
#
# `start` and `env` print one line on standard output, `export SLURM_CONF=<dir>/slurm.conf`; all
# progress goes to standard error, so `eval "$(scripts/slurm/local_cluster.sh start)"` sets up the
# calling shell. `start` is idempotent: when the cluster already runs it only prints that line.
#
# Everything lives in one state directory, SLURM_LOCAL_DIR (default /tmp/pipeline-slurm): the
# slurm.conf, a munge key and socket of its own, the daemons' pid files, logs, spool and state, and
# jobcomp.txt, one line per finished job. Nothing under /etc is written, and a munged already
# running on the machine is left alone. `stop` signals only the processes named in the pid files
# that `start` wrote. The design note docs/design/slurm.md explains each setting.
#
# Environment: SLURM_LOCAL_DIR (state directory), SLURM_LOCAL_TIMEOUT (seconds to wait for each
# daemon and for the node to become idle, default 60).
set -euo pipefail

STATE_DIR=${SLURM_LOCAL_DIR:-/tmp/pipeline-slurm}
TIMEOUT=${SLURM_LOCAL_TIMEOUT:-60}
CONF=$STATE_DIR/slurm.conf
MUNGE_DIR=$STATE_DIR/munge
MUNGE_SOCKET=$MUNGE_DIR/munge.socket
LOG_DIR=$STATE_DIR/log
PACKAGES=(slurm-wlm munge)
# The daemons in the order they start; `stop` goes through them backwards.
DAEMONS=(munged slurmctld slurmd)

log() { printf 'local_cluster: %s\n' "$*" >&2; }
die() {
    log "error: $*"
    exit 1
}

usage() {
    sed -n '2,/^set -euo/p' "$0" | sed -e '$d' -e 's/^# \{0,1\}//' >&2
    exit 2
}

export_line() { printf 'export SLURM_CONF=%s\n' "$CONF"; }

# munged runs as the munge user and so writes its pid file into the directory that user owns.
pid_file() {
    if [[ $1 == munged ]]; then
        printf '%s/munged.pid\n' "$MUNGE_DIR"
    else
        printf '%s/%s.pid\n' "$STATE_DIR" "$1"
    fi
}

# The pid of a daemon started by this script if it is still alive and is that program, else nothing.
live_pid() {
    local file pid comm
    file=$(pid_file "$1")
    [[ -r $file ]] || return 0
    pid=$(tr -dc '0-9' <"$file")
    [[ -n $pid ]] || return 0
    comm=$(cat "/proc/$pid/comm" 2>/dev/null) || return 0
    # Debian installs slurmctld-wlm and slurmd-wlm behind update-alternatives symlinks.
    [[ $comm == "$1" || $comm == "$1-wlm" ]] && printf '%s\n' "$pid"
    return 0
}

is_running() { [[ -n $(live_pid "$1") ]]; }

# Waits until the command succeeds, up to TIMEOUT seconds; on timeout prints the log's tail and fails.
wait_for() {
    local what=$1 logfile=$2
    shift 2
    local deadline=$((SECONDS + TIMEOUT))
    until "$@" >/dev/null 2>&1; do
        if ((SECONDS >= deadline)); then
            log "timed out after ${TIMEOUT}s waiting for $what; last lines of $logfile:"
            # Both daemons log that they cannot load the PMIx MPI plugin; that is not the cause.
            if [[ -r $logfile ]]; then
                grep -v 'pmix\|MPI: Cannot create context' "$logfile" | tail -n 20 >&2
            else
                log "(no log at $logfile)"
            fi
            die "gave up waiting for $what; \`$0 stop\` stops the daemons that did start"
        fi
        sleep 0.5
    done
}

have_packages() {
    command -v slurmctld && command -v slurmd && command -v sbatch && command -v munged
} >/dev/null 2>&1

# Installs Debian's packages without letting their maintainer scripts start the distribution's
# own services (they would read /etc/slurm/slurm.conf, which this script never writes).
install_packages() {
    have_packages && return 0
    local policy=/usr/sbin/policy-rc.d
    if [[ ! -e $policy ]]; then
        printf '#!/bin/sh\nexit 101\n' >"$policy"
        chmod 755 "$policy"
        trap 'rm -f /usr/sbin/policy-rc.d' EXIT
    fi
    log "installing ${PACKAGES[*]} with apt-get"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${PACKAGES[@]}" >/dev/null
    have_packages || die "apt-get installed ${PACKAGES[*]} but slurmctld, slurmd, sbatch or munged is still missing"
}

# Memory for the node in MiB: 90% of what the kernel reports available now, so that slurmd, which
# checks that the node has at least RealMemory, never drains the node for lack of memory.
real_memory_mib() {
    awk '/^MemAvailable:/ { m = int($2 / 1024 * 0.9); print (m > 0 ? m : 1) }' /proc/meminfo
}

write_conf() {
    local host cpus mem
    host=$(hostname -s)
    cpus=$(nproc)
    mem=$(real_memory_mib)
    cat >"$CONF.tmp" <<EOF
# Written by scripts/slurm/local_cluster.sh: a single-node cluster on $host. See docs/design/slurm.md.
ClusterName=pipeline-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$STATE_DIR/slurmctld
SlurmdSpoolDir=$STATE_DIR/slurmd
SlurmctldPidFile=$(pid_file slurmctld)
SlurmdPidFile=$(pid_file slurmd)
SlurmctldLogFile=$LOG_DIR/slurmctld.log
SlurmdLogFile=$LOG_DIR/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$STATE_DIR/jobcomp.txt
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
MinJobAge=3600
KillWait=30
InactiveLimit=0
MailProg=/bin/true
EnforcePartLimits=ALL
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    mv "$CONF.tmp" "$CONF"
}

make_dirs() {
    mkdir -p "$STATE_DIR" "$STATE_DIR/slurmctld" "$STATE_DIR/slurmd" "$LOG_DIR" "$MUNGE_DIR"
    chmod 755 "$STATE_DIR"
    # munged refuses a socket or key directory that others may write to.
    chown munge:munge "$MUNGE_DIR"
    chmod 755 "$MUNGE_DIR"
}

munge_works() { munge -n -S "$MUNGE_SOCKET" | unmunge -S "$MUNGE_SOCKET"; }

start_munged() {
    is_running munged && return 0
    local key=$MUNGE_DIR/munge.key
    if [[ ! -s $key ]]; then
        runuser -u munge -- mungekey --create --keyfile="$key"
    fi
    runuser -u munge -- munged --socket="$MUNGE_SOCKET" --key-file="$key" \
        --pid-file="$(pid_file munged)" --log-file="$MUNGE_DIR/munged.log" \
        --seed-file="$MUNGE_DIR/munged.seed"
    wait_for "munged (munge -n | unmunge)" "$MUNGE_DIR/munged.log" munge_works
}

start_slurmctld() {
    is_running slurmctld && return 0
    slurmctld -f "$CONF"
    wait_for "slurmctld (scontrol ping)" "$LOG_DIR/slurmctld.log" scontrol ping
}

start_slurmd() {
    is_running slurmd && return 0
    slurmd -f "$CONF"
}

node_idle() {
    local state
    state=$(sinfo --noheader --nodes="$(hostname -s)" --format=%t)
    [[ $state == idle || $state == mix || $state == alloc ]]
}

cmd_start() {
    export SLURM_CONF=$CONF
    ((EUID == 0)) || die "start needs root: slurmd runs each job as its submitting user"
    if is_running munged && is_running slurmctld && is_running slurmd; then
        log "already running (state in $STATE_DIR)"
        export_line
        return 0
    fi
    install_packages
    make_dirs
    # Rewritten only while slurmctld is down, so that a running controller and the file agree.
    is_running slurmctld || write_conf
    start_munged
    start_slurmctld
    start_slurmd
    wait_for "node $(hostname -s) to become idle (sinfo)" "$LOG_DIR/slurmd.log" node_idle
    log "running: $(sinfo --noheader --format='partition %P, node %N, %c CPUs, %m MiB, state %t')"
    export_line
}

# Cancels every job of this cluster and waits for the queue to empty, so that no slurmstepd or job
# outlives its slurmd.
drain_queue() {
    is_running slurmctld || return 0
    local ids
    ids=$(squeue --noheader --format=%i 2>/dev/null) || return 0
    [[ -n $ids ]] || return 0
    log "cancelling the jobs still queued: $(tr '\n' ' ' <<<"$ids")"
    # shellcheck disable=SC2086 # one argument per job id
    scancel $ids || true
    local deadline=$((SECONDS + TIMEOUT))
    while [[ -n $(squeue --noheader --format=%i 2>/dev/null) ]] && ((SECONDS < deadline)); do
        sleep 1
    done
    ids=$(squeue --noheader --format=%i 2>/dev/null) || true
    [[ -z $ids ]] || log "warning: jobs $(tr '\n' ' ' <<<"$ids")still there after ${TIMEOUT}s; their slurmstepd may outlive slurmd"
}

stop_daemon() {
    local name=$1 pid deadline
    pid=$(live_pid "$name")
    if [[ -z $pid ]]; then
        rm -f "$(pid_file "$name")"
        return 0
    fi
    log "stopping $name (pid $pid)"
    kill -TERM "$pid" 2>/dev/null || true
    deadline=$((SECONDS + TIMEOUT))
    while [[ -e /proc/$pid ]] && ((SECONDS < deadline)); do
        sleep 0.2
    done
    if [[ -e /proc/$pid ]]; then
        log "$name (pid $pid) ignored SIGTERM for ${TIMEOUT}s; sending SIGKILL"
        kill -KILL "$pid" 2>/dev/null || true
    fi
    rm -f "$(pid_file "$name")"
}

cmd_stop() {
    export SLURM_CONF=$CONF
    drain_queue
    local i
    for ((i = ${#DAEMONS[@]} - 1; i >= 0; i--)); do
        stop_daemon "${DAEMONS[i]}"
    done
    log "stopped (state kept in $STATE_DIR)"
}

cmd_status() {
    export SLURM_CONF=$CONF
    local name pid all=1
    for name in "${DAEMONS[@]}"; do
        pid=$(live_pid "$name")
        if [[ -n $pid ]]; then
            printf '%-10s running, pid %s\n' "$name" "$pid"
        else
            printf '%-10s stopped\n' "$name"
            all=0
        fi
    done
    if is_running slurmctld; then
        sinfo --Node --long || true
        squeue --format='%.8i %.10j %.10T %.10M %R' || true
    fi
    ((all)) || return 3
    export_line
}

main() {
    [[ $# -eq 1 ]] || usage
    case $1 in
    start) cmd_start ;;
    stop) cmd_stop ;;
    status) cmd_status ;;
    env) export_line ;;
    *) usage ;;
    esac
}

main "$@"
