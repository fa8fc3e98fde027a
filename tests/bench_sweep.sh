#!/usr/bin/env bash
# Benchmark: the 244-run sweep of the paper's figures (MG-1 and MG-2, with and without
# settlement, 100 to 700 km/h every 10 km/h, 12 spans), on all cores.
# Prints wall times; asserts nothing about them.
# usage: bench_sweep.sh MAGLEV   (run from the project root)
set -eu
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
now() { date +%s.%N; }
grid=$("$maglev" study yau2009 --grid) # the paper's speeds, defined once (src/core/include/yau2009.h)
for law in flux-gap flux-pi; do
	gains=()
	[ "$law" = flux-gap ] && gains=(--set controller.kp=auto --set controller.ki=auto)
	t0=$(now)
	runs=0
	for v in 1 2; do
		for settle in none bowl; do
			"$maglev" sweep scenes/yau2009-mg$v.scene --set controller.law=$law "${gains[@]}" \
				--set settlement.profile=$settle --speed "$grid" --csv "$tmp/s.csv" --quiet
			runs=$((runs + $(grep -vc '^#' "$tmp/s.csv") - 1))
		done
	done
	t1=$(now)
	printf '%s: %d runs in %s s wall on %s cores\n' "$law" "$runs" \
		"$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')" "$(nproc)"
done
