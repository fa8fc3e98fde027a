#!/usr/bin/env bash
# assets/slurm/sweep.sbatch on a real Slurm: a one-node cluster of Debian's
# slurm-wlm and munge brought up in a temp folder (a private munge key and
# socket, a slurm.conf found through SLURM_CONF, the node line from slurmd -C,
# no cgroups), the sweep submitted as the script's header says, the merged
# file checked byte for byte against the one-machine sweep; then a task
# cancelled mid-run, the merge saying what is missing, the one shard run
# again by index and merged.  Needs root (slurmd runs the jobs as their user)
# and the packages: skipped, visibly, without them.  CI installs them in a
# step of its own (.ci/run); README's quick start does not (they would start
# daemons on a user's machine).
# usage: test_slurm.sh MAGLEV   (run from the project root)
set -u
maglev=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
tmp=$(mktemp -d)
pids=()
teardown() { # set before the bring-up: whatever came up goes down
	for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
	for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
	rm -rf "$tmp"
}
trap teardown EXIT
. "$(dirname "$0")/lib.sh"

[ "$(id -u)" -eq 0 ] || skip_all "a one-node Slurm needs root (slurmd runs jobs as their user)"
for c in munged munge slurmctld slurmd sbatch squeue scancel scontrol sinfo; do
	command -v "$c" >/dev/null ||
		skip_all "no $c (apt-get install slurm-wlm munge: .ci/run's Slurm step)"
done
sbatch_script=$PWD/assets/slurm/sweep.sbatch
scene=$PWD/scenes/default.scene

# ---- a one-node Slurm ----
free_port() { # a TCP port nothing listens on, from $1 up
	local p=$1
	while (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; do p=$((p + 1)); done
	echo "$p"
}
mkdir -m 0755 "$tmp/munge" # munged refuses a socket folder others may write
mkdir "$tmp/state" "$tmp/spool" "$tmp/log"
head -c 1024 /dev/urandom >"$tmp/munge/key"
chmod 0400 "$tmp/munge/key"
munged -F -f --socket="$tmp/munge/sock" --key-file="$tmp/munge/key" \
	--log-file="$tmp/log/munged.log" --pid-file="$tmp/munge/pid" \
	--seed-file="$tmp/munge/seed" >"$tmp/log/munged.out" 2>&1 &
pids+=($!)
wait_for "[ -S '$tmp/munge/sock' ]" 10
check "munged: a credential made is decoded" bash -c \
	"munge -S '$tmp/munge/sock' -n | unmunge -S '$tmp/munge/sock' | grep -q 'STATUS: *Success'"

port=$(free_port 26817)
dport=$(free_port $((port + 1)))
host=$(hostname -s)
cat >"$tmp/slurm.conf" <<EOF
ClusterName=maglevtest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/sock
SlurmctldPort=$port
SlurmdPort=$dport
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
$(slurmd -C | head -1) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -D -i >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
node_idle() { timeout 5 sinfo -h -o %T 2>/dev/null | grep -qx idle; }
if ! wait_for node_idle 30; then
	bad "the one-node Slurm comes up (sinfo: idle)" "$tmp/log/slurmctld.log"
	finish
	exit 1
fi
ok "the one-node Slurm comes up (sinfo: idle, $(slurmd -C | head -1 | grep -o 'CPUs=[0-9]*'))"

# Waits up to $1 s for the queue to empty; false at once when a job pends for a reason it
# never leaves (a request no node meets), with the queue shown.
queue_drains() {
	local end=$((SECONDS + $1)) q
	while [ $SECONDS -lt $end ]; do
		q=$(timeout 5 squeue -h -o '%i %T %r') || return 1
		[ -z "$q" ] && return 0
		if grep -qE 'PartitionConfig|DependencyNeverSatisfied|BadConstraints' <<<"$q"; then
			echo "$q" >&2
			return 1
		fi
		sleep 0.2
	done
	timeout 5 squeue >&2
	return 1
}
job_state() { timeout 5 scontrol show job "$1" | grep -o 'JobState=[A-Z]*' | head -1; }

# ---- the sweep, submitted as the header says ----
sweep="--speed 100:700:40 --set guideway.spans=4"
"$maglev" sweep "$scene" $sweep --csv "$tmp/one.csv" --quiet
mkdir "$tmp/a"
(cd "$tmp/a" && MAGLEV=$maglev MAGLEV_SCENE=$scene MAGLEV_SWEEP=$sweep MAGLEV_SHARDS=4 \
	bash "$sbatch_script" submit --cpus-per-task=1 >"$tmp/submit.out" 2>"$tmp/submit.err")
check "submit: exit 0, says the array and the merge" \
	grep -qE '^submitted: shards 1-4 as array job [0-9]+, the merge as job [0-9]+ after it$' "$tmp/submit.out"
array=$(sed -n 's/.*array job \([0-9]*\).*/\1/p' "$tmp/submit.out")
merge=$(sed -n 's/.*the merge as job \([0-9]*\).*/\1/p' "$tmp/submit.out")
check_showing "the array and the merge run to their end (no job left pending)" "$tmp/log/slurmctld.log" \
	queue_drains 120
for k in 1 2 3 4; do
	check "array task $k: COMPLETED" test "$(job_state "${array}_$k")" = JobState=COMPLETED
done
check "the merge: COMPLETED" test "$(job_state "$merge")" = JobState=COMPLETED
check "the merged file is byte for byte the one-machine sweep" cmp "$tmp/one.csv" "$tmp/a/sweep.csv"
check "the merge's log is maglev-merge-JOB.log (not JOB_4294967294)" bash -c \
	"[ -f '$tmp/a/maglev-merge-$merge.log' ] && ! ls '$tmp/a' | grep -q 4294967294"
check "the shards' logs are maglev-sweep-JOB_TASK.log" test -f "$tmp/a/maglev-sweep-${array}_3.log"

# ---- the header's #SBATCH --cpus-per-task=4 on a node of fewer CPUs: said, not silent ----
cpus=$(sinfo -h -o %c | sort -n | tail -1)
if [ "$cpus" -lt 4 ]; then
	mkdir "$tmp/b"
	(cd "$tmp/b" && MAGLEV=$maglev MAGLEV_SCENE=$scene MAGLEV_SWEEP=$sweep MAGLEV_SHARDS=2 \
		bash "$sbatch_script" submit >"$tmp/b.out" 2>"$tmp/b.err")
	check_showing "submit asking for more CPUs than the node has: warns, names the fix" "$tmp/b.err" \
		grep -q "pends for PartitionConfig: .*submit --cpus-per-task=$cpus" "$tmp/b.err"
	scancel "$(sed -n 's/.*array job \([0-9]*\).*/\1/p' "$tmp/b.out")" \
		"$(sed -n 's/.*the merge as job \([0-9]*\).*/\1/p' "$tmp/b.out")"
	queue_drains 30 2>/dev/null
else
	skip "the pending warning (this node has $cpus CPUs: the header's 4 fit)"
fi

# ---- a task cancelled mid-run, then its shard run again by index and merged ----
long="--speed 100:700:1" # 601 runs, about 4 s a shard: long enough to be cancelled mid-run
"$maglev" sweep "$scene" $long --csv "$tmp/one_slow.csv" --quiet
mkdir "$tmp/c"
(cd "$tmp/c" && MAGLEV=$maglev MAGLEV_SCENE=$scene MAGLEV_SWEEP=$long MAGLEV_SHARDS=4 \
	bash "$sbatch_script" submit --cpus-per-task=1 >"$tmp/c.out" 2>"$tmp/c.err")
array=$(sed -n 's/.*array job \([0-9]*\).*/\1/p' "$tmp/c.out")
merge=$(sed -n 's/.*the merge as job \([0-9]*\).*/\1/p' "$tmp/c.out")
task2_running() { timeout 5 squeue -h -o '%i %T' | grep -qx "${array}_2 RUNNING"; }
# the shard's rows so far: a running sweep keeps them in FILE.tmp.PID.N until it ends
rows2() { cat "$tmp/c/sweep.csv.shard-2-of-4.csv"* 2>/dev/null | grep -c '^[0-9]'; }
# cancelled once its first rows are written (rows come 32 a batch): on a busy machine a
# fixed wait could cancel it before any row, or after its last
if wait_for task2_running 120 && wait_for '[ "$(rows2)" -ge 1 ]' 120; then
	scancel "${array}_2"
	ok "task 2 cancelled while it ran, with $(rows2) rows written"
else
	bad "task 2 cancelled while it ran (it was never seen running with rows written)"
fi
check "after the cancel, the array and the merge still end (afterany: no DependencyNeverSatisfied)" \
	queue_drains 120
merge_says_missing() {
	local st
	st=$(job_state "$merge")
	echo "merge $merge: $st" >&2
	cat "$tmp/c/maglev-merge-$merge.log" >&2
	[ "$st" = JobState=FAILED ] &&
		grep -q 'is missing (.* of 601 runs): a shard is missing or unfinished' \
			"$tmp/c/maglev-merge-$merge.log"
}
check "the merge fails, saying which runs are missing" merge_says_missing
kept=$(grep -c '^[0-9]' "$tmp/c/sweep.csv.shard-2-of-4.csv" 2>/dev/null)
check "the cancelled shard kept its finished rows, fewer than its share ($kept of 150)" \
	test "${kept:-0}" -ge 1 -a "${kept:-0}" -lt 150
# the header's second recovery: shard 2 of 4 again by its index, then a merge after it
again=$(cd "$tmp/c" && MAGLEV=$maglev MAGLEV_SCENE=$scene MAGLEV_SWEEP=$long MAGLEV_SHARDS=4 \
	sbatch --parsable --array=2 --cpus-per-task=1 "$sbatch_script")
again=${again%%;*}
merge2=$(cd "$tmp/c" && MAGLEV=$maglev MAGLEV_SHARDS=4 MAGLEV_MERGE=1 sbatch --parsable \
	--dependency=afterok:"$again" --output=maglev-merge-%j.log --cpus-per-task=1 "$sbatch_script")
merge2=${merge2%%;*}
check "the shard run again by index and its merge end" queue_drains 120
check "the index run alone is shard 2 of 4 (MAGLEV_SHARDS), not a sweep of one shard" \
	grep -q '^# maglev sweep runs=601 shard=2/4 ' "$tmp/c/sweep.csv.shard-2-of-4.csv"
check "the resumed merge is byte for byte the one-machine sweep" cmp "$tmp/one_slow.csv" "$tmp/c/sweep.csv"
check "the merge after it: COMPLETED" test "$(job_state "$merge2")" = JobState=COMPLETED
check "an index outside MAGLEV_SHARDS is refused by the task" bash -c \
	"cd '$tmp/c' && MAGLEV='$maglev' MAGLEV_SHARDS=4 SLURM_ARRAY_TASK_ID=5 bash '$sbatch_script' 2>&1 | grep -q 'array index 5 is not a shard of MAGLEV_SHARDS=4'"

finish
