#!/usr/bin/env bash
# A real Slurm cluster on this machine (docs/guide/src/cluster.md, "A Slurm cluster in CI"): starts munged,
# slurmctld and slurmd with a generated single-node configuration, submits
# scripts/slurm-sweep.sbatch as a 4-task job array over a 2 x 2 grid of short runs and
# scripts/slurm-merge.sbatch after it (--dependency=afterok), waits for both, checks that
# the merged file has the same rows as an unsharded `gearscope sweep` of the same grid,
# and stops the daemons it started (by their pids). Where a daemon cannot start, it
# fails with the daemon's log; it never skips. Needs root (munged and slurmd run as
# root) and Debian's slurm-wlm and munge (scripts/setup.sh installs them).
#
#   GEARSCOPE=target/release/gearscope bash scripts/slurm-test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$PWD"
GEARSCOPE="$(realpath "${GEARSCOPE:-$(command -v gearscope)}")"
SECONDS=0
work="$(mktemp -d /tmp/gearscope-slurm.XXXXXX)"
chmod 755 "$work"
pids=()
fail() {
  echo "slurm-test: $*" >&2
  for log in "$work"/log/*.log; do
    [ -f "$log" ] && { echo "--- $log" >&2; tail -n 40 "$log" >&2; }
  done
  exit 1
}
stop() {
  for pid in "${pids[@]}"; do
    kill "$pid" 2>/dev/null || true
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
}
trap stop EXIT
[ "$(id -u)" -eq 0 ] || fail "needs root (munged and slurmd run as root), running as $(id -un)"
for cmd in munged slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$cmd" >/dev/null || fail "$cmd not found: run scripts/setup.sh (slurm-wlm, munge)"
done
mkdir -p "$work"/{log,state,spool,munge,out}
chmod 700 "$work/munge"

# munge: its own key, socket and pid file, so a system munged is not disturbed.
key="$work/munge/munge.key"
dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
chmod 400 "$key"
socket="$work/munge/munge.socket"
munged --force --key-file="$key" --socket="$socket" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/log/munged.log" --seed-file="$work/munge/seed" \
  || fail "munged did not start"
for _ in $(seq 50); do [ -s "$work/munge/munged.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/munge/munged.pid")")

# The single-node cluster: this host, its CPUs, no cgroups.
host="$(hostname -s)"
cpus="$(nproc)"
mem_mb="$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))"
export SLURM_CONF="$work/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=gearscope-ci
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" -i || fail "slurmctld did not start"
for _ in $(seq 50); do [ -s "$work/slurmctld.pid" ] && break; sleep 0.1; done
[ -s "$work/slurmctld.pid" ] || fail "slurmctld wrote no pid file"
pids+=("$(cat "$work/slurmctld.pid")")
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 50); do [ -s "$work/slurmd.pid" ] && break; sleep 0.1; done
[ -s "$work/slurmd.pid" ] || fail "slurmd wrote no pid file"
pids+=("$(cat "$work/slurmd.pid")")
state=""
for _ in $(seq 120); do
  state="$(sinfo -h -n "$host" -o %T 2>/dev/null || true)"
  [ "$state" = "idle" ] && break
  sleep 0.5
done
[ "$state" = "idle" ] || fail "the node is '$state', not idle, after 60 s"
echo "slurm-test: cluster up ($host, $cpus CPUs) after ${SECONDS} s"

# The guide's array script over a 2 x 2 grid, then the merge job after it.
export GEARSCOPE BREAKAGES=0,1 SPEEDS=197,237 DURATION=0.2 OUT_DIR="$work/out"
array="$(sbatch --parsable --array=0-3 --cpus-per-task=1 \
  --output="$work/out/array-%A_%a.log" "$repo/scripts/slurm-sweep.sbatch")" \
  || fail "sbatch of the array failed"
merge="$(sbatch --parsable --dependency="afterok:$array" --output="$work/out/merge-%j.log" \
  "$repo/scripts/slurm-merge.sbatch")" || fail "sbatch of the merge failed"
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ] && break
  sleep 0.5
done
merge_state="$(scontrol show job "$merge" | grep -o 'JobState=[A-Z_]*' | head -1)"
if [ "$merge_state" != "JobState=COMPLETED" ]; then
  for f in "$work"/out/*.log; do echo "--- $f" >&2; cat "$f" >&2; done
  fail "the merge job ended in $merge_state (array $array: $(scontrol show job "$array" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr '\n' ' '))"
fi

# The merged file against an unsharded sweep of the same grid: the same rows.
"$GEARSCOPE" sweep --breakage "$BREAKAGES" --speed "$SPEEDS" --duration "$DURATION" \
  --out "$work/unsharded.csv" > /dev/null 2>&1
diff <(grep -v '^#' "$work/unsharded.csv") <(grep -v '^#' "$work/out/sweep.csv") \
  || fail "the merged rows differ from the unsharded sweep's"
rows="$(grep -vc '^#' "$work/out/sweep.csv")"
[ "$rows" -eq 5 ] || fail "expected a header and 4 rows in the merged file, got $rows lines"
echo "slurm-test: 4-task array $array and merge $merge completed; merged rows equal the unsharded sweep's; ${SECONDS} s in all"
rm -rf "$work"
