#!/usr/bin/env bash
# The run's summary says one number for each thing, in every face (docs/model.md
# sec. 9, 9.1b, 9.4): each girder's f1, f3 and deck band from its own modes in
# the text, the JSON ("girders", derived.f1 the lowest), the CSV's '#' lines,
# `maglev modes`, the sweep's reference lines; checked against the girder's
# modes (`maglev modes`), a finite-element model written apart
# (tests/girder_fe.py) and closed forms; each car's peaks at its own front;
# `maglev modes --csv` at 40 points on each span.
# usage: test_summary.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
here=$(cd "$(dirname "$0")" && pwd)
py=/usr/bin/python3
[ -x "$py" ] || py=python3
fe_py=
for c in /usr/bin/python3 python3; do
	if "$c" -c 'import numpy, scipy.linalg' 2>/dev/null; then
		fe_py=$c
		break
	fi
done

# the default section: EI 2.5e7 kN*m^2, m 3.76 t/m
EI=2.5e10
MASS=3760

# girder NAME "SPAN LENGTHS" STIFFNESS --set ...: the run's faces against its modes and the FE
girder() {
	local name=$1 lengths=$2 k=$3
	shift 3
	"$maglev" run default "$@" --json "$tmp/$name.json" --csv "$tmp/$name.csv" >"$tmp/$name.txt" 2>"$tmp/$name.err"
	local rc=$?
	check "$name: the run ends (completed or contact: exit $rc)" test $rc -eq 0 -o $rc -eq 3
	"$maglev" modes default "$@" >"$tmp/$name.modes"
	# the JSON, the text and the CSV's '#' lines say the girder's own modes (maglev modes)
	check_showing "$name: JSON derived, girders, text and CSV # lines agree with maglev modes" "$tmp/$name.txt" \
		"$py" - "$tmp/$name" <<'EOF'
import json, re, sys
base = sys.argv[1]
j = json.load(open(base + ".json"))
g = j["girders"][0]
d = j["derived"]
modes = [float(m.group(1)) for m in re.finditer(r"^ +\d+ +([0-9.e+]+) +[0-9.]+ +girder 1, mode", open(base + ".modes").read(), re.M)]
band = re.search(r"modes up to ([0-9.e+]+) Hz, (\d+) of them", open(base + ".modes").read())
assert len(j["girders"]) == 1, j["girders"]
assert (d["f1"], d["deck_freq"], d["deck_modes"]) == (g["f1"], g["deck_freq"], g["deck_modes"]), (d, g)
assert "%.6g" % g["f1"] == "%.6g" % modes[0], (g["f1"], modes[0])
assert "%.6g" % g["f3"] == "%.6g" % modes[2], (g["f3"], modes[2])
assert "%.4g" % g["deck_freq"] == band.group(1) and g["deck_modes"] == int(band.group(2)), (g, band.groups())
assert g["deck_modes"] == sum(f <= g["deck_freq"] for f in modes), (g, modes)
assert g["modes"] == len(modes)
txt = open(base + ".txt").read()
first = g["spans"][0]
spans = "spans %d-%d" % (first, g["spans"][-1])
line = "girder 1   %s: f1 %.4g Hz, f3 %.4g Hz; a_deck band %.4g Hz, %d of %d modes" % (
    spans, g["f1"], g["f3"], g["deck_freq"], g["deck_modes"], g["modes"])
assert re.search(r"^guideway .* f1 %s Hz, " % re.escape("%.4g" % g["f1"]), txt, re.M), "guideway line"
assert ("\n" + line + "\n") in txt, line
assert "modes up to %.4g Hz, %d of %d of the girder" % (g["deck_freq"], g["deck_modes"], g["modes"]) in txt
csv = open(base + ".csv").read()
assert ("\n# " + line + "\n") in csv, "CSV # line"
EOF
	if [ -z "$fe_py" ]; then
		skip "$name: f1, f3 and the band against finite elements (no python3 with numpy and scipy)"
		return
	fi
	"$fe_py" "$here/girder_fe.py" $EI $MASS "$k" $lengths >"$tmp/$name.fe"
	# FE error below 1e-7 for these modes (h^4 at 40 elements a span); the JSON has 9 digits
	check_showing "$name: f1, f3, band and its modes = the finite elements' (1e-6)" "$tmp/$name.fe" \
		"$py" - "$tmp/$name" <<'EOF'
import json, sys
base = sys.argv[1]
g = json.load(open(base + ".json"))["girders"][0]
fe = [float(x) for x in open(base + ".fe")]
assert abs(g["f1"] / fe[0] - 1) < 1e-6 and abs(g["f3"] / fe[2] - 1) < 1e-6, (g, fe[:3])
band = max(30.0, 1.5 * fe[0], fe[2])
assert abs(g["deck_freq"] / band - 1) < 1e-6, (g["deck_freq"], band)
assert g["deck_modes"] == sum(f <= band for f in fe), (g["deck_modes"], fe)
EOF
}

# 20/25/20 m continuous (span 1 as a simple span would say 10.126 Hz, 91.13 Hz)
girder unequal "20 25 20" rigid --set guideway.spans=3 --set guideway.continuous=3 \
	--set guideway.span_lengths=20,25,20
check "unequal: f1 8.2019 Hz, f3 15.408 Hz; 30 Hz, 3 modes" grep -q \
	"^girder 1   spans 1-3: f1 8.202 Hz, f3 15.41 Hz; a_deck band 30 Hz, 3 of 60 modes$" "$tmp/unequal.txt"
# 5 equal continuous spans: 7 modes up to 30 Hz (the first band of 5, then 25.9 and 27.4 Hz)
girder five "25 25 25 25 25" rigid --set guideway.spans=5 --set guideway.continuous=5
# 2 spans on 100 MN/m supports
girder springs "25 25" 1e8 --set guideway.spans=2 --set guideway.continuous=2 \
	--set guideway.support_stiffness=1e8
check "springs: the JSON gives each support's stiffness" "$py" -c "
import json; g = json.load(open('$tmp/springs.json'))['girders'][0]
assert g['supports'] == [0, 1, 2] and g['support_stiffness'] == [1e8, 1e8, 1e8], g"
# 2 equal continuous spans on rigid supports: closed forms
girder two "25 25" rigid --set guideway.spans=2 --set guideway.continuous=2
check "closed forms: 2 equal spans f1 = pi/(2 L^2) sqrt(EI/m), f3 = 4 f1; 5 spans f1 the same" "$py" -c "
import json, math
f = math.pi / (2 * 25.0**2) * math.sqrt($EI / $MASS)
g = json.load(open('$tmp/two.json'))['girders'][0]
assert abs(g['f1'] / f - 1) < 1e-8 and abs(g['f3'] / (4 * f) - 1) < 1e-8, (g, f)
assert g['deck_freq'] == 30 and g['deck_modes'] == 3, g
g = json.load(open('$tmp/five.json'))['girders'][0]
assert abs(g['f1'] / f - 1) < 1e-8 and g['deck_modes'] == 7, (g, f)
g = json.load(open('$tmp/unequal.json'))['girders'][0]
assert g['supports'] == [0, 1, 2, 3] and g['support_stiffness'] == [None] * 4, g
assert g['support_rotation'] == [0] * 4, g"

check "the JSON's girders give each support's rotational restraint: 0 pinned, N*m/rad, null clamped" bash -c \
	"'$maglev' run default --set guideway.continuous=2 --set 'guideway.support_rotation=rigid,5e9,0,0,0,0,0,0,0,0,0,0,0' --json '$tmp/rot.json' >/dev/null && '$py' -c \"
import json
g = json.load(open('$tmp/rot.json'))['girders']
assert g[0]['support_rotation'] == [None, 5e9, 0] and g[1]['support_rotation'] == [0, 0, 0], g
\""

# girders of their own: 12 spans in girders of 5, 5 and 2; derived.f1 the lowest
"$maglev" run default --set guideway.continuous=5 --json "$tmp/mixed.json" --csv "$tmp/mixed.csv" \
	>"$tmp/mixed.txt" 2>&1
check_showing "girders of 5, 5, 2: each its spans, supports and band; derived the lowest f1's" "$tmp/mixed.txt" \
	"$py" -c "
import json, math
j = json.load(open('$tmp/mixed.json'))
g = j['girders']
assert [x['spans'] for x in g] == [[1, 2, 3, 4, 5], [6, 7, 8, 9, 10], [11, 12]], g
assert [x['supports'] for x in g] == [list(range(6)), list(range(5, 11)), [10, 11, 12]], g
assert [x['deck_modes'] for x in g] == [7, 7, 3] and [x['modes'] for x in g] == [100, 100, 40], g
f = math.pi / (2 * 25.0**2) * math.sqrt($EI / $MASS)
assert abs(g[2]['f3'] / (4 * f) - 1) < 1e-8, g[2]
low = min(g, key=lambda x: x['f1'])
assert j['derived']['f1'] == low['f1'] and j['derived']['deck_modes'] == low['deck_modes'], j['derived']"
check "girders of 5, 5, 2: a line per alike run of girders" grep -q \
	"^girders 1-2 spans 1-10, 5 each: f1 6.481 Hz, f3 8.991 Hz; a_deck band 30 Hz, 7 of 100 modes each$" "$tmp/mixed.txt"
check "girders of 5, 5, 2: the last girder's own line" grep -q \
	"^girder 3   spans 11-12: f1 6.481 Hz, f3 25.92 Hz; a_deck band 30 Hz, 3 of 40 modes$" "$tmp/mixed.txt"
check "girders of 5, 5, 2: the span table says each girder has its band" grep -q \
	"acceleration a_deck (each girder's modes up to its band above" "$tmp/mixed.txt"
check "girders of 5, 5, 2: the CSV's two # girder lines are the text's" bash -c \
	"diff <(grep '^girder' '$tmp/mixed.txt') <(sed -n 's/^# \(girder\)/\1/p' '$tmp/mixed.csv') &&
	 test \$(grep -c '^# girder' '$tmp/mixed.csv') -eq 2"

# the paper's spans: the closed form, as the run integrates them
"$maglev" run default --json "$tmp/paper.json" >"$tmp/paper.txt"
check "the paper's spans: one line for the 12, f3 = 9 f1 = 58.33 Hz, 3 of 20 modes" grep -q \
	"^girders 1-12 spans 1-12, a span each: f1 6.481 Hz, f3 58.33 Hz; a_deck band 58.33 Hz, 3 of 20 modes each$" \
	"$tmp/paper.txt"

# fewer than three modes kept: f3 is still the girder's, and a_deck takes what it keeps.  Two
# 12 m spans, 1 mode a span: f1 = 28.13 Hz, f2 = 43.94 Hz > 1.5 f1, f3 = 4 f1 = 112.5 Hz
"$maglev" run default --set guideway.span_length=12m --set guideway.continuous=2 --set guideway.modes=1 \
	--json "$tmp/few.json" --csv "$tmp/few.csv" -q
check "two modes kept: the band reaches f3 = 4 f1 = 112.5 Hz (the girder's, not kept), both modes in it" "$py" -c "
import json, math
f = math.pi / (2 * 12.0**2) * math.sqrt($EI / $MASS)
g = json.load(open('$tmp/few.json'))['girders'][0]
assert abs(g['f3'] / (4 * f) - 1) < 1e-8 and g['deck_freq'] == g['f3'] and g['deck_modes'] == 2, g"
check "two modes kept, both in the band: the run's a_deck is its every-mode a_point at every step" "$py" -c "
rows = [r.strip().split(',') for r in open('$tmp/few.csv') if not r.startswith('#')]
h = rows[0]
for j in range(1, 13):
    d, p = h.index('deck_acc_%d [m/s^2]' % j), h.index('point_acc_%d [m/s^2]' % j)
    assert all(r[d] == r[p] for r in rows[1:]), j"

# the sweep's reference lines: the girder's f1 (span 1 as a simple span would be 10.126 Hz)
"$maglev" sweep default --speed 300:500:100 --set guideway.spans=3 --set guideway.continuous=3 \
	--set guideway.span_lengths=20,25,20 --csv "$tmp/sweep.csv" -q
check "sweep: the span f1 families at the girder's f1 = 8.20188 Hz" bash -c \
	"grep '^# reference,.*span f1' '$tmp/sweep.csv' | cut -d, -f4 | sort -u | grep -qx 8.20188"

# --- each car's peaks at its own front: 2 cars 26 m apart (l + car_gap), 250 km/h (car 2 the worst)
"$maglev" run default --set train.cars=2 --set run.speed=250km/h --json "$tmp/train.json" >"$tmp/train.txt"
check_showing "train: every car's peak at x_train_front = v t, x_car_front = v t - (c - 1) 26 m" "$tmp/train.txt" \
	"$py" -c "
import json
j = json.load(open('$tmp/train.json'))
v = 250 / 3.6
for c in j['cars']:
    for name, p in c['peaks'].items():
        assert abs(p['x_train_front'] - v * p['t']) < 1e-6, (c['car'], name, p)
        assert abs(p['x_car_front'] - (v * p['t'] - (c['car'] - 1) * 26.0)) < 1e-6, (c['car'], name, p)
        assert p['car'] == c['car']
for s in j['spans']:
    assert 'x_train_front_deck_acc' in s and 'x_front_deck_acc' not in s"
check_showing "train: the worst car (2) named, and whose front x is" "$tmp/train.txt" grep -q \
	"^  (car 2, the worst ride of the 2: the largest car body acceleration; x is car 2's front)$" "$tmp/train.txt"
check_showing "train: the peak table's x is car 2's own front" "$tmp/train.txt" "$py" -c "
import json, re
p = json.load(open('$tmp/train.json'))['cars'][1]['peaks']
txt = open('$tmp/train.txt').read()
for label, key in [('car body acceleration', 'body_acc'), ('frame acceleration', 'frame_acc'),
                   ('minimum gap', 'gap_min'), ('largest coil current', 'current_max'),
                   ('coil voltage, max \|V\|', 'voltage_max')]:
    m = re.search(r'^  %s .* ([0-9.]+) +([-0-9.]+) +[-0-9.]+ +[-0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+$' % label, txt, re.M)
    assert m and m.group(1) == '%.4f' % p[key]['t'] and m.group(2) == '%.2f' % p[key]['x_car_front'], (label, m and m.groups(), p[key])"
check "train: the signs line says which x is whose" grep -q "x is the car's own front (magnet 1) in the peak" "$tmp/train.txt"

# --- maglev modes --csv: 40 points on each span, its own length / 40 apart, each support once
"$maglev" modes default --set guideway.spans=3 --set guideway.continuous=3 \
	--set guideway.span_lengths=20,25,20 --set guideway.modes=2 --csv "$tmp/shapes.csv" >/dev/null
check "modes CSV, 20/25/20 m: 40 uniform points on each span, the 4 supports once, phi = 0 there" "$py" -c "
rows = [r.strip().split(',') for r in open('$tmp/shapes.csv')][1:]
want = [20 * k / 40 for k in range(40)] + [20 + 25 * k / 40 for k in range(40)] + \
       [45 + 20 * k / 40 for k in range(40)] + [65.0]
for mode in range(1, 7):
    x = [float(r[3]) for r in rows if r[1] == str(mode)]
    assert len(x) == 121 and all(abs(a - b) < 1e-6 for a, b in zip(x, want)), (mode, x[:3], x[40:43])
    for r in rows:
        if r[1] == str(mode) and float(r[3]) in (0.0, 20.0, 45.0, 65.0):
            assert abs(float(r[5])) < 1e-9, r
assert len(rows) == 6 * 121"
check "help modes: 40 uniform points on each span" bash -c \
	"'$maglev' help modes | tr -s ' \n' ' ' | grep -q '40 uniform points on each span (its own length / 40 apart), each support once'"
# the peak table's columns at each peak's instant are named under it, each symbol of its header once
sed -n "/^  at each peak's instant:/,/^\$/p" "$tmp/paper.txt" | tr -s ' \n' ' ' >"$tmp/legend.txt"
check "run: the legend under the peak table names every column at the peak's instant" grep -qxF \
	" at each peak's instant: a_v car body acceleration; a_b frame acceleration; h_min minimum gap; i_max largest coil current; |V|max coil voltage, max |V| " \
	"$tmp/legend.txt"
check "run: the sprung model's legend names only its own columns (a_v, a_b)" bash -c \
	"'$maglev' run default --set vehicle.model=sprung | grep -qx \"  at each peak's instant: a_v car body acceleration; a_b frame acceleration\""
check "run: the force model has no peak table and no legend" bash -c \
	"! '$maglev' run default --set vehicle.model=force | grep -q \"at each peak's instant\""
finish
