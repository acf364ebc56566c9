#!/bin/bash
# ctest cluster.SlurmJobArrayMergesToASingleRun (label `cluster`): starts a single-node SLURM
# cluster on this machine from Debian's packages (munged, slurmctld and slurmd as root, on
# loopback, in a scratch folder: proctrack/linuxproc, task/none, no accounting), submits
# cluster/slurm_array.sh, the script docs/cli.md#slurm links, as a 2-task job array on a small study,
# waits for it, merges the two shards, and compares the merged database with a single run of the
# same study (every stored value but ids, claims and timings). Stops the daemons it started.
# Exit 77 (ctest: skipped, with the reason) when SLURM cannot start here: not root, or the
# packages (slurm-wlm, munge: cmake/setup.sh deps) are missing.
#   usage: slurm_array_test.sh NEEDLESTEER_EXE SOURCE_DIR [STUDY]
set -uo pipefail
export PATH="$PATH:/usr/sbin:/sbin"  # munged, slurmctld, slurmd
exe=$(readlink -f "$1")
src=$(readlink -f "$2")
study=${3:-$src/studies/smoke.yaml}

skip() { echo "SKIPPED: $*"; exit 77; }
fail() { echo "FAILED: $*"; for f in "$work"/*.log "$work"/munge/log "$work"/slurm-*.out; do [ -f "$f" ] && { echo "--- $f"; tail -n 20 "$f"; }; done; exit 1; }

[ "$(id -u)" -eq 0 ] || skip "not root: slurmd must run as root to start jobs"
for c in munged slurmctld slurmd sbatch sinfo squeue scancel sqlite3; do
  command -v "$c" >/dev/null || skip "$c is not installed (cmake/setup.sh deps installs slurm-wlm, munge and sqlite3)"
done

work=$(mktemp -d /tmp/needlesteer_slurm_XXXXXX)
chmod 755 "$work"  # munged wants every folder above its socket searchable
mkdir -p "$work/munge" "$work/ctld" "$work/slurmd" "$work/shards" "$work/tmp"
export SLURM_CONF=$work/slurm.conf

stop_daemons() {
  if [ -f "$work/slurmctld.pid" ]; then
    scancel --quiet --full "--name=$(basename "$src/cluster/slurm_array.sh")" 2>/dev/null || true
    for _ in $(seq 50); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.1; done
  fi
  local pids=()
  for f in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    [ -f "$f" ] && pids+=("$(cat "$f")")
  done
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 100); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap stop_daemons EXIT

t0=$(date +%s%N)
seconds() { local ms=$((($(date +%s%N) - t0) / 1000000)); printf "%d.%03d" $((ms / 1000)) $((ms % 1000)); }
# munge: a fresh key, its own socket.
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --socket="$work/munge/socket" --key-file="$work/munge/munge.key" --log-file="$work/munge/log" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/seed" \
  || skip "munged cannot start here: $(tail -n 1 "$work/munge/log" 2>/dev/null)"

# slurm: one node (this machine, on loopback), ports picked at random in 20000-39999.
host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
cpus=$(nproc)
cat > "$SLURM_CONF" <<CONF
ClusterName=needlesteer-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/socket
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$work/ctld
SlurmdSpoolDir=$work/slurmd
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" || skip "slurmctld cannot start here: $(tail -n 1 "$work/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" || skip "slurmd cannot start here: $(tail -n 1 "$work/slurmd.log" 2>/dev/null)"
for _ in $(seq 300); do
  state=$(sinfo -h -o %t 2>/dev/null)
  [ "$state" = "idle" ] && break
  sleep 0.1
done
[ "$state" = "idle" ] || skip "the SLURM node did not come up within 30 s (state '$state')"
echo "slurm: cluster up after $(seconds) s (node $host, $cpus CPUs, ports $port-$((port + 1)))"

# The job script, as a 2-task array, 1 CPU per task (shards 0/2 and 1/2).
cd "$work" || fail "no scratch folder"
STUDY=$study SHARDS=$work/shards TMPDIR=$work/tmp PATH="$(dirname "$exe"):$PATH" \
  timeout 300 sbatch --wait --array=0-1 --cpus-per-task=1 --output="$work/slurm-%A_%a.out" \
  "$src/cluster/slurm_array.sh" || fail "the job array failed (sbatch --wait: $?)"
echo "slurm: job array finished after $(seconds) s"
[ -f "$work/shards/shard_0.sqlite" ] && [ -f "$work/shards/shard_1.sqlite" ] || fail "the shards were not copied to \$SHARDS: $(ls "$work/shards")"

"$exe" merge "$work/merged.sqlite" "$work/shards"/shard_*.sqlite || fail "merge failed"
"$exe" study "$study" --quiet --threads 2 --db "$work/single.sqlite" || fail "the single run failed"

# Every stored value (exactly: quote() prints a REAL's every bit) except ids, claims and timings,
# keyed by (variant idx, trial index, step).
cols() {  # table, columns to skip, prefix
  sqlite3 "$work/single.sqlite" "SELECT group_concat('quote($3' || name || ')', ', ') FROM pragma_table_info('$1')
                                 WHERE name NOT IN ($2) ORDER BY cid"
}
trial_cols=$(cols trial "'id', 'variant_id', 'wall_s', 'finished_at', 'end_mm_ms', 'end_inv_ms', 'end_fe_ms', 'mean_step_ms', 'owner', 'heartbeat'" t.)
step_cols=$(cols step "'trial_id', 'mm_ms', 'inv_ms', 'fe_ms'" s.)
dump() {
  sqlite3 "$1" "SELECT v.idx, $trial_cols FROM trial t JOIN variant v ON t.variant_id = v.id ORDER BY v.idx, t.trial_index;
                SELECT v.idx, t.trial_index, $step_cols FROM step s JOIN trial t ON s.trial_id = t.id
                JOIN variant v ON t.variant_id = v.id ORDER BY v.idx, t.trial_index, s.step;"
}
dump "$work/single.sqlite" > "$work/single.txt"
dump "$work/merged.sqlite" > "$work/merged.txt"
trials=$(sqlite3 "$work/single.sqlite" "SELECT COUNT(*) FROM trial WHERE status = 'done'")
steps=$(sqlite3 "$work/single.sqlite" "SELECT COUNT(*) FROM step")
[ "$trials" -ge 2 ] && [ "$steps" -gt 0 ] || fail "the single run stored $trials done trials, $steps steps: nothing to compare"
for s in 0 1; do
  n=$(sqlite3 "$work/shards/shard_$s.sqlite" "SELECT COUNT(*) FROM trial")
  [ "$n" -gt 0 ] || fail "shard $s holds no trial"
done
cmp -s "$work/single.txt" "$work/merged.txt" || { diff "$work/single.txt" "$work/merged.txt" | head -n 20; fail "the merged shards differ from the single run"; }
echo "slurm: merged shards equal the single run ($trials trials, $steps steps, $(wc -c < "$work/single.txt") bytes compared)"
echo "slurm: passed after $(seconds) s"
