#!/usr/bin/env bash
# maglev plot as a whole process (start-up, reading the CSV, drawing, encoding,
# writing): the default run's two accelerations, 2925 rows, as a 1600x1000 PNG,
# an SVG and a PDF, the median of 9 runs each; and, where python3-matplotlib is
# installed, the same figure drawn by it (tests/bench_plot_mpl.py), with the
# ratio.  Prints; asserts nothing about times.
set -eu
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$maglev" run scenes/default.scene -q --csv "$tmp/run.csv"
median() { # COMMAND...: the median wall time of 9 runs, ms
	local i t0 t1
	for i in 1 2 3 4 5 6 7 8 9; do
		t0=$(date +%s%N)
		"$@" >/dev/null
		t1=$(date +%s%N)
		echo $(((t1 - t0) / 1000))
	done | sort -n | sed -n 5p | awk '{ printf "%.1f", $1 / 1000 }'
}
for ext in png svg pdf; do
	echo "maglev plot run.csv --out f.$ext: $(median "$maglev" plot "$tmp/run.csv" --out "$tmp/f.$ext") ms (median of 9, whole process)"
done
png=$(median "$maglev" plot "$tmp/run.csv" --out "$tmp/f.png")
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
if "$py" -c 'import matplotlib' 2>/dev/null; then
	mpl=$(median "$py" "$(dirname "$0")/bench_plot_mpl.py" "$tmp/run.csv" "$tmp/m.png")
	echo "python3-matplotlib (Agg), the same figure as a PNG: $mpl ms"
	awk -v a="$png" -v b="$mpl" 'BEGIN { printf "maglev plot / matplotlib: %.2f of its time\n", a / b }'
else
	echo "python3-matplotlib is not installed: no yardstick (apt-get install python3-matplotlib)"
fi
