#!/usr/bin/env bash
# The CSV files as the tools people load them with read them: pandas
# read_csv(path, comment='#') and numpy genfromtxt(path, delimiter=',',
# names=True), one call each, every row and column there, the values SI;
# times and positions to the resolution of the step; a run's CSV carries the
# scene it was run with.  Skipped as a whole (TAP "1..0 # SKIP") where no python3 has numpy and pandas.
# usage: test_csv.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"

py=
for c in python3 /usr/bin/python3; do
	if command -v "$c" >/dev/null && "$c" -c 'import numpy, pandas' 2>/dev/null; then
		py=$c
		break
	fi
done
if [ -z "$py" ]; then
	skip_all "no python3 with numpy and pandas (apt-get install python3-numpy python3-pandas)"
fi

"$maglev" sweep scenes/default.scene --set guideway.spans=2 --set settlement.profile=none --speed 300:500:100 \
	--over vehicle.gap=14:16:1 --csv "$tmp/sw.csv" -q
"$maglev" run scenes/default.scene --set guideway.spans=2 --set settlement.profile=none --set run.speed=250km/h \
	--csv "$tmp/run.csv" --json "$tmp/run.json" -q

cat >"$tmp/read.py" <<'PY'
import sys, numpy as np, pandas as pd
kind, path = sys.argv[1], sys.argv[2]
header = open(path).readline().rstrip('\n').split(',')
df = pd.read_csv(path, comment='#')
a = np.genfromtxt(path, delimiter=',', names=True)
assert list(df.columns) == header, (list(df.columns)[:3], header[:3])
assert len(a.dtype.names) == len(header), (len(a.dtype.names), len(header))
if kind == 'sweep':
    assert len(df) == 9 and len(a) == 9, (len(df), len(a))
    v = sorted(set(df['run.speed [m/s]']))
    assert np.allclose(v, [300 / 3.6, 400 / 3.6, 500 / 3.6], rtol=1e-12), v
    g = sorted(set(df['vehicle.gap [m]']))
    assert np.allclose(g, [0.014, 0.015, 0.016], rtol=1e-12), g
    assert np.allclose(a['runspeed_ms'], df['run.speed [m/s]'], rtol=0, atol=0)
    assert (df['outcome'] == 'completed').all()
else:
    assert len(df) == len(a) == 1 + int(sys.argv[3]), (len(df), len(a))
    t, x = a['t_s'], a['x_front_m']
    assert np.all(np.diff(t) > 0) and np.all(np.diff(x) > 0), 'steps told apart'
    # 1 ms steps at 250 km/h: x = v t to the 1/100 of a step the columns keep
    assert np.allclose(x, 250 / 3.6 * t, rtol=0, atol=1e-3), np.max(np.abs(x - 250 / 3.6 * t))
print('ok', kind, len(df), 'rows', len(header), 'columns')
PY
steps=$(sed -n 's/.*"result": {"outcome": "completed", "steps": \([0-9]*\),.*/\1/p' "$tmp/run.json")
check "sweep CSV: pandas read_csv(comment='#') and numpy genfromtxt(names=True) load it whole, SI" \
	"$py" "$tmp/read.py" sweep "$tmp/sw.csv"
check "run CSV: both readers load every step; t and x_front tell every step apart" \
	"$py" "$tmp/read.py" run "$tmp/run.csv" "$steps"
check "sweep CSV: the header is the first line (its last column the check), the sweep's identity the second" \
	bash -c "head -1 '$tmp/sw.csv' | grep -q '^run,run.speed \[m/s\],vehicle.gap \[m\],outcome,.*,check$' && sed -n 2p '$tmp/sw.csv' | grep -q '^# maglev sweep runs=9 shard=1/1 id=[0-9a-f]\{16\} params=[0-9a-f]\{16\} over='"

# the run's CSV carries its scene: its listing, "# " taken off, reruns it to the same peaks
sed -n '/^# the scene as run/,$ { /^# the scene as run/d; s/^# //p }' "$tmp/run.csv" >"$tmp/again.scene"
check "run CSV: the scene listing after the rows is a scene file" "$maglev" check "$tmp/again.scene"
"$maglev" run "$tmp/again.scene" --json "$tmp/again.json" -q
check "run CSV: that scene reruns the run to the same peaks" \
	cmp <(sed '/"scene"/d' "$tmp/run.json") <(sed '/"scene"/d' "$tmp/again.json")
check "run CSV: names the scene and its overrides" \
	grep -q '^# maglev .* run scene=.*default.scene set=guideway.spans=2 set=settlement.profile=none set=run.speed=250km/h$' "$tmp/run.csv"

# positions past 1 km keep millimetres (6 significant digits kept centimetres)
"$maglev" run scenes/default.scene --set guideway.spans=3 --set guideway.span_length=400m --set guideway.ei=1e14 \
	--set run.speed=300km/h --set run.dt=0.1ms --set irregularity.enabled=no \
	--set settlement.profile=none --csv "$tmp/long.csv" --every 10 -q
check "x_front past 1 km: every written step has its own position" bash -c \
	"awk -F, 'NR > 2 && !/^#/ && \$2 + 0 <= last + 0 { bad = 1 } NR > 1 { last = \$2 } END { exit bad }' '$tmp/long.csv' && grep -q '^[0-9.]*,1[0-9][0-9][0-9]\.[0-9][0-9][0-9][0-9][0-9],' '$tmp/long.csv'"
finish
