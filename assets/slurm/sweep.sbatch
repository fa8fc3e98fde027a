#!/bin/bash
# A maglev sweep split over a Slurm job array: each array task runs one shard
# (maglev sweep --shard K/N), then one job that runs after the whole array
# merges the shards into the file one machine writes (maglev merge).
#
# Submit from the folder the results go to:
#   MAGLEV_SCENE=default MAGLEV_SWEEP="--speed 100:700:10" bash sweep.sbatch submit [SBATCH OPTIONS]
# which runs
#   sbatch --array=1-$MAGLEV_SHARDS [SBATCH OPTIONS] sweep.sbatch          (the shards)
#   sbatch --dependency=afterany:JOB [SBATCH OPTIONS] --cpus-per-task=1 sweep.sbatch (the merge)
# SBATCH OPTIONS go to both (the merge needs one CPU) and override the
# #SBATCH lines below: on nodes of fewer than 4 CPUs give --cpus-per-task=N
# (a job asking for more CPUs than a node has stays pending, Reason
# PartitionConfig; submit warns of it), and --partition, --time as needed.
# Logs: maglev-sweep-JOB_TASK.log for the shards, maglev-merge-JOB.log.
#
# When a task fails, is cancelled or times out, the merge still runs and
# says which shard is missing ("run 7 is missing ... a shard is missing or
# unfinished").  To finish the sweep, either
#   - submit again with the same settings: every task resumes its shard
#     (--resume), so finished shards end at once, and a new merge follows; or
#   - run the one shard again, then merge:
#       MAGLEV_SHARDS=8 sbatch --array=3 sweep.sbatch   (shard 3 of 8)
#       MAGLEV_SHARDS=8 MAGLEV_MERGE=1 sbatch --dependency=afterok:JOB \
#           --output=maglev-merge-%j.log sweep.sbatch
#     (MAGLEV_SHARDS names the sweep's shard count: an array of one index
#     is otherwise a sweep of one shard).
#
# Settings (environment, exported to the jobs):
#   MAGLEV_SCENE   the scene file or installed name (default: default)
#   MAGLEV_SWEEP   the sweep's axes and overrides, as maglev sweep takes them
#                  (default: --speed 100:700:10)
#   MAGLEV_SHARDS  the number of shards: the array's size for submit
#                  (default 8); set, a task is shard SLURM_ARRAY_TASK_ID of it
#   MAGLEV_OUT     the merged file (default: sweep.csv); shards go to
#                  MAGLEV_OUT.shard-K-of-N.csv beside it
#   MAGLEV         the maglev program (default: maglev on PATH)
#SBATCH --job-name=maglev-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=maglev-sweep-%A_%a.log
set -euo pipefail
maglev=${MAGLEV:-maglev}
scene=${MAGLEV_SCENE:-default}
read -r -a sweep <<<"${MAGLEV_SWEEP:---speed 100:700:10}"
out=${MAGLEV_OUT:-sweep.csv}

# Says on stderr when job pends for a reason it will never leave (a request no node meets).
warn_pending() {
	local reason i
	for i in 1 2 3 4 5 6 7 8 9 10; do
		reason=$(squeue -h -j "$1" -o %r 2>/dev/null | sort -u | tr '\n' ' ')
		case $reason in
		*PartitionConfig* | *ReqNodeNotAvail* | *BadConstraints*)
			echo "sweep.sbatch: job $1 pends for ${reason% }: it asks for more than a node of" \
				"the partition has; cancel it (scancel $1) and submit with fewer," \
				"e.g. submit --cpus-per-task=$(sinfo -h -o %c 2>/dev/null | sort -n | tail -1)" >&2
			return 0
			;;
		'' | *None* | *Priority*) sleep 0.2 ;;
		*) return 0 ;;
		esac
	done
}

if [ "${1:-}" = submit ]; then
	shift # the rest are sbatch's options, for both jobs
	shards=${MAGLEV_SHARDS:-8}
	job=$(sbatch --array=1-"$shards" --parsable --export=ALL,MAGLEV_SHARDS="$shards" "$@" "$0")
	job=${job%%;*} # "JOBID;CLUSTER" on federated clusters
	merge=$(sbatch --parsable --dependency=afterany:"$job" \
		--export=ALL,MAGLEV_MERGE=1,MAGLEV_SHARDS="$shards" --job-name=maglev-merge \
		--output=maglev-merge-%j.log "$@" --cpus-per-task=1 "$0")
	echo "submitted: shards 1-$shards as array job $job, the merge as job ${merge%%;*} after it"
	warn_pending "$job"
	exit 0
fi

if [ "${MAGLEV_MERGE:-0}" = 1 ]; then # the job after the array: merge what the shards wrote
	n=${MAGLEV_SHARDS:?MAGLEV_SHARDS: the number of shards}
	files=()
	for k in $(seq 1 "$n"); do
		files+=("$out.shard-$k-of-$n.csv")
	done
	exec "$maglev" merge "$out" "${files[@]}"
fi

# an array task: its shard, K of N
: "${SLURM_ARRAY_TASK_ID:?run by sbatch --array (or: bash sweep.sbatch submit)}"
if [ -n "${MAGLEV_SHARDS:-}" ]; then # the sweep's count given: the task's index is its shard
	n=$MAGLEV_SHARDS
	k=$SLURM_ARRAY_TASK_ID
	if [ "$k" -lt 1 ] || [ "$k" -gt "$n" ]; then
		echo "sweep.sbatch: array index $k is not a shard of MAGLEV_SHARDS=$n (1..$n)" >&2
		exit 2
	fi
else # K counted from the array's first index, N its size
	first=${SLURM_ARRAY_TASK_MIN:-1}
	n=${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT: the size of the array}
	k=$((SLURM_ARRAY_TASK_ID - first + 1))
fi
jobs=()
[ -n "${SLURM_CPUS_PER_TASK:-}" ] && jobs=(--jobs "$SLURM_CPUS_PER_TASK")
exec "$maglev" sweep "$scene" "${sweep[@]}" --shard "$k/$n" "${jobs[@]}" \
	--csv "$out.shard-$k-of-$n.csv" --resume --quiet
