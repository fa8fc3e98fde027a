#!/usr/bin/env bash
# A fuzz run from a seed corpus: tests/fuzz/run.sh FUZZER DIR [TARGET]
# TARGET scene (default: the scene parser, corpus/ and regressions/, scene.dict) or rail
# (the rail file reader, corpus_rail/ and regressions_rail/, rail.dict);
# FUZZ_SECONDS (default 60) of libFuzzer on all cores but one; new inputs go to
# a scratch folder, so the committed corpus only changes by hand.  A failing
# input is kept as $FUZZ_ARTIFACTS/crash-* (default: the scratch folder) and
# fails the test: add it to tests/fuzz/regressions/ (regressions_rail/) once fixed.
set -u
fuzzer=$1 dir=$2 target=${3:-scene}
case $target in
scene) seeds=("$dir/corpus" "$dir/regressions") max_len=4096 ;;
rail) seeds=("$dir/corpus_rail" "$dir/regressions_rail") max_len=16384 ;;
*) echo "run.sh: unknown target '$target' (scene or rail)" >&2; exit 2 ;;
esac
seconds=${FUZZ_SECONDS:-60}
work=$(mktemp -d)
artifacts=${FUZZ_ARTIFACTS:-$work}
mkdir -p "$artifacts"
trap 'rm -rf "$work/new"' EXIT
mkdir "$work/new"
jobs=$(( $(nproc) > 1 ? $(nproc) - 1 : 1 ))
echo "fuzzing $target for ${seconds}s on $jobs worker(s); artifacts in $artifacts"
"$fuzzer" -max_total_time="$seconds" -dict="$dir/$target.dict" -max_len="$max_len" \
	-timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
	-artifact_prefix="$artifacts/" \
	"$work/new" "${seeds[@]}" 2>&1 | tail -n 40
rc=${PIPESTATUS[0]}
found=$(find "$artifacts" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'timeout-*' -o -maxdepth 1 -name 'oom-*' | head -n 5)
if [ "$rc" -ne 0 ] || [ -n "$found" ]; then
	echo "FAIL: the fuzzer found failing inputs (exit $rc): $found"
	exit 1
fi
echo "ok: no failing input in ${seconds}s ($(ls "$work/new" | wc -l) new corpus entries)"
