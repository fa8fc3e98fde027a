#!/usr/bin/env bash
# A fuzz run of the scene parser from the seed corpus: tests/fuzz/run.sh FUZZER DIR
# FUZZ_SECONDS (default 60) of libFuzzer on all cores but one; new inputs go to
# a scratch folder, so the committed corpus only changes by hand.  A failing
# input is kept as $FUZZ_ARTIFACTS/crash-* (default: the scratch folder) and
# fails the test: add it to tests/fuzz/regressions/ once fixed.
set -u
fuzzer=$1 dir=$2
seconds=${FUZZ_SECONDS:-60}
work=$(mktemp -d)
artifacts=${FUZZ_ARTIFACTS:-$work}
mkdir -p "$artifacts"
trap 'rm -rf "$work/new"' EXIT
mkdir "$work/new"
jobs=$(( $(nproc) > 1 ? $(nproc) - 1 : 1 ))
echo "fuzzing for ${seconds}s on $jobs worker(s); artifacts in $artifacts"
"$fuzzer" -max_total_time="$seconds" -dict="$dir/scene.dict" -max_len=4096 \
	-timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
	-artifact_prefix="$artifacts/" \
	"$work/new" "$dir/corpus" "$dir/regressions" 2>&1 | tail -n 40
rc=${PIPESTATUS[0]}
found=$(find "$artifacts" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'timeout-*' -o -maxdepth 1 -name 'oom-*' | head -n 5)
if [ "$rc" -ne 0 ] || [ -n "$found" ]; then
	echo "FAIL: the fuzzer found failing inputs (exit $rc): $found"
	exit 1
fi
echo "ok: no failing input in ${seconds}s ($(ls "$work/new" | wc -l) new corpus entries)"
