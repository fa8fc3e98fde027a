#!/usr/bin/env bash
# Benchmark: `maglev bode default --csv` on continuous girders of 48, 96, 192
# and 396 modes (docs/model.md sec. 8.3.1), whole process: the median of 3
# CPU times (user + system, GNU time: the machine is shared) each.  Prints;
# asserts nothing about times.
# usage: bench_bode.sh MAGLEV   (run from the project root)
set -eu
maglev=$1
if [ ! -x /usr/bin/time ]; then
	echo "1..0 # SKIP GNU time (/usr/bin/time) not installed"
	exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp scenes/default.scene "$tmp/"
printf '%-8s %-28s %s\n' modes settings "CPU s (median of 3)"
for cfg in "2 24 48" "4 24 96" "8 24 192" "12 33 396"; do
	set -- $cfg
	times=()
	for r in 1 2 3; do
		/usr/bin/time -o "$tmp/t" -f '%U %S' "$maglev" bode "$tmp/default.scene" \
			--set guideway.continuous=$1 --set guideway.modes=$2 --csv "$tmp/l.csv" >/dev/null
		times+=("$(awk '{ printf "%.2f", $1 + $2 }' "$tmp/t")")
	done
	printf '%-8s %-28s %s\n' "$3" "continuous=$1 modes=$2" \
		"$(printf '%s\n' "${times[@]}" | sort -n | sed -n 2p)"
done
