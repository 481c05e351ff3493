#!/usr/bin/env bash
# A real one-node Slurm cluster on localhost, in a temporary folder: installs Debian's
# slurm-wlm and munge when they are missing (as root or through sudo), starts munged,
# slurmctld and slurmd with their own key, socket, ports and state, submits a 4-variant
# `pba sweep --slurm` and a 4-piece `pba render-pieces --slurm`, checks the CSV and the joined
# video against the same work run here, and stops everything it started (trap).
#
#   tests/slurm/run_local_cluster.sh [PBA_BINARY]
#
# Exit 0: passed; 1: a check failed; 77: skipped (Slurm could not be installed or started;
# ctest reports it as skipped, with the reason on stderr). Safe to run twice; it touches no
# system configuration (SLURM_CONF and the munge socket point into the temporary folder).
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
pba="$(realpath "${1:-$here/../../build/pba}")"
job="$here/tiny_drop.toml"

skip() { echo "run_local_cluster: SKIPPED: $*" >&2; exit 77; }
fail() { echo "run_local_cluster: FAILED: $*" >&2; exit 1; }

[ -x "$pba" ] || fail "no pba binary at $pba"

# --- install (optional: skipped where it cannot be done) ---
missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    sudo -n true 2>/dev/null || skip "${missing[*]} not installed, and no root or password-less sudo to install them"
    sudo="sudo -n"
  fi
  echo "run_local_cluster: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  { $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" ||
    { $sudo apt-get update -qq && $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"; }
  } >/dev/null 2>&1 || skip "apt-get could not install ${missing[*]} (offline?)"
fi
for c in munged slurmctld slurmd sbatch squeue scontrol; do
  command -v "$c" >/dev/null || skip "$c is missing after installing slurm-wlm and munge"
done
# slurmd runs the tasks as the submitting user; it must start as root to do that.
[ "$(id -u)" -eq 0 ] || skip "slurmd needs root here (run as root, or install slurm-wlm and run the cluster yourself)"

# --- a cluster of its own in a temporary folder ---
tmp="$(mktemp -d -t pba-slurm.XXXXXX)"
cleanup() {
  [ -f "$tmp/slurm.conf" ] && SLURM_CONF="$tmp/slurm.conf" scancel --quiet --user="$(id -un)" 2>/dev/null
  for f in "$tmp"/slurmd.pid "$tmp"/slurmctld.pid "$tmp"/munged.pid; do
    [ -f "$f" ] && kill "$(cat "$f")" 2>/dev/null
  done
  sleep 1
  for f in "$tmp"/slurmd.pid "$tmp"/slurmctld.pid "$tmp"/munged.pid; do
    [ -f "$f" ] && kill -9 "$(cat "$f")" 2>/dev/null
  done
  if [ -n "${PBA_KEEP_TEST_OUTPUT:-}" ]; then
    echo "run_local_cluster: kept $tmp" >&2
  else
    rm -rf "$tmp"
  fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM
mkdir -p "$tmp"/{state,spool,munge,work}
chmod 700 "$tmp/munge"

dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
munged --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.sock" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge/seed" \
  2>>"$tmp/munged.log" || skip "munged did not start: $(tail -n 3 "$tmp/munged.log")"

host="$(hostname -s)"
cpus="$(nproc)"
port=$(( 20000 + ($$ % 20000) ))
user="$(id -un)"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=pbatest
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool/%n
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2
MinJobAge=600
SlurmdTimeout=60
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=2048 State=UNKNOWN
PartitionName=pba Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
# SBATCH_* from the caller's environment must not steer the test cluster.
unset SBATCH_PARTITION SBATCH_ACCOUNT SBATCH_QOS

slurmctld -i 2>>"$tmp/slurmctld.log" || skip "slurmctld did not start: $(tail -n 3 "$tmp/slurmctld.log")"
slurmd 2>>"$tmp/slurmd.log" || skip "slurmd did not start: $(tail -n 3 "$tmp/slurmd.log")"
for _ in $(seq 60); do
  state="$(sinfo -h -n "$host" -o %t 2>/dev/null)"
  [ "$state" = "idle" ] && break
  sleep 1
done
[ "$state" = "idle" ] || skip "the node did not come up (state '$state'): $(tail -n 3 "$tmp/slurmd.log")"
echo "run_local_cluster: one-node Slurm up on $host ($cpus CPUs), folder $tmp" >&2

# Waits until every job id given has left the queue (done, failed or cancelled).
wait_jobs() {
  for _ in $(seq 240); do
    local left=0
    for id in "$@"; do
      local s
      s="$(scontrol show job "$id" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1)"
      case "$s" in JobState=PENDING|JobState=RUNNING|JobState=CONFIGURING|JobState=COMPLETING) left=1 ;; esac
    done
    [ $left -eq 0 ] && return 0
    sleep 1
  done
  squeue >&2
  return 1
}

cd "$tmp/work" || fail "no work folder"
vary=(--vary "object[0].material.young=2e4,6e4" --vary "object[0].material.poisson=0.25,0.3")

# --- a 4-variant sweep ---
ids="$("$pba" sweep "$job" "${vary[@]}" -o slurm-sweep --slurm --cpus 1 --quiet)" ||
  fail "pba sweep --slurm: exit $?"
# shellcheck disable=SC2086
wait_jobs $ids || fail "the sweep's jobs ($ids) did not finish in 4 minutes"
[ -f slurm-sweep/results.csv ] || fail "no slurm-sweep/results.csv; logs: $(cat slurm-sweep/slurm/*.out 2>/dev/null | tail -n 5)"
"$pba" sweep "$job" "${vary[@]}" -o local-sweep --jobs 2 --quiet || fail "the local sweep failed"
# Every column but the two timings (wall_seconds, phyxel_steps_per_second: the last two).
strip() { cut -d, -f1-"$(( $(head -n 1 "$1" | tr ',' '\n' | wc -l) - 2 ))" "$1"; }
[ "$(grep -c ',ok,' slurm-sweep/results.csv)" -eq 4 ] ||
  fail "not 4 variants ok on Slurm: $(cat slurm-sweep/results.csv)"
diff <(strip slurm-sweep/results.csv) <(strip local-sweep/results.csv) >&2 ||
  fail "the Slurm sweep's results differ from the local ones"
echo "run_local_cluster: sweep of 4 variants on Slurm = local ($ids)" >&2

# --- a clip in 4 pieces: simulation job, piece array, concat ---
ids="$("$pba" render-pieces "$job" --cache cache --pieces 4 -o slurm.mp4 --slurm --cpus 1 --quiet)" ||
  fail "pba render-pieces --slurm: exit $?"
# shellcheck disable=SC2086
wait_jobs $ids || fail "the pieces' jobs ($ids) did not finish in 4 minutes"
[ -f slurm.mp4 ] || fail "no slurm.mp4; logs: $(tail -n 5 slurm.mp4.pieces/slurm/*.out 2>/dev/null)"
pieces=(slurm.mp4.pieces/piece_*.mkv)
[ ${#pieces[@]} -eq 4 ] || fail "not 4 pieces: ${pieces[*]}"
"$pba" render "$job" -o single.mp4 --quiet || fail "the local render failed"
cmp slurm.mp4 single.mp4 >&2 || fail "the video joined on Slurm differs from a render in one go"
echo "run_local_cluster: clip in 4 pieces on Slurm = one local render ($ids)" >&2
echo "run_local_cluster: passed" >&2
