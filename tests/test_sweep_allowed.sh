#!/usr/bin/env bash
# The sweep's answer (docs/model.md sec. 9.9, src/core/allowed.c, src/cli/sweep_allowed.c):
#  - Fryba's moving constant force on one undamped simple span (vehicle.model = force, one
#    load point), only criteria.deflection_ratio set: the speed where L/u_d crosses the
#    limit, found here from the modal series of the beam's own parameters (numpy), is the
#    sweep's allowed speed within the linear interpolation's error on the sweep's grid
#    (computed here too) and the modal truncation's;
#  - the use column is limit u_d / L of the same row's elastic_1 column;
#  - the default scene over 300:450:10 km/h fails deck_acc in a band about 380 km/h that
#    passes again above it: the allowed speed is the band's lower edge, both edges are the
#    linear crossings of |deck_acc| / 5 m/s^2 recomputed from the file's deck_acc column;
#  - a range that passes throughout, one that fails at its first point, and contact (the
#    paper's MG-1) at the first point, each said in words;
#  - merge of shards and --resume of a cut file write the one-machine file byte for byte,
#    the '# allowed:' and '# fails:' lines with it; a shard has no '# allowed:' line;
#  - maglev plot of the default scene over 100:700:10 draws deck_acc's limit as a red line
#    and shades its two failing bands, whose widths in px are the '# fails:' lines' km/h at
#    the scale their starts' distance gives, to 2 px; without those lines, neither;
#  - a two-key sweep has one allowed line per value of the other key; --json has the
#    allowed value, the bands and each point's uses, equal to the CSV's; --json --shard and
#    --json onto --csv's file are refused; no criterion set: no use column and no answer.
# usage: test_sweep_allowed.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
mkdir "$tmp/scenes"
cp scenes/default.scene scenes/yau2009-mg1.scene "$tmp/scenes/"
scene=$tmp/scenes/default.scene

# ---- Fryba: one force on one undamped span ----
cat >"$tmp/scenes/span.scene" <<'SCENE'
[guideway]
spans = 1
span_length = 25 m
ei = 2.5e7 kN*m^2
mass = 3.76 t/m
damping = 0
modes = 20
[settlement]
profile = none
[irregularity]
enabled = no
[vehicle]
model = force
magnets = 1
magnet_layout = uniform
length = 25 m
frame_mass = 1200 kg/m
body_mass = 600 kg/m
magnet_mass = 500 kg
[criteria]
deck_acc = none
body_acc = none
sperling = none
gap_min = none
deflection_ratio = 3000
[run]
dt = 0.5 ms
gravity = 9.81 m/s^2
SCENE
"$maglev" sweep "$tmp/scenes/span.scene" --speed 100:500:10 --csv "$tmp/fs.csv" --json "$tmp/fs.json" -q
check "force on one span: the sweep and its JSON are written" test -s "$tmp/fs.json"

# The peak mid-span deflection of an undamped simple span under one constant force F at v
# (Fryba 1972, ch. 1): odd modes j, q_j = 2F/(mL)/(w_j^2 - W_j^2) (sin W_j t - W_j/w_j sin w_j t),
# W_j = j pi v / L, while the force is on the span, then the free vibration it leaves until the
# run ends (the car's rear, 12.5 m behind its one load, leaves the span: M-1.1).  The crossing
# of use = R u / L = 1 by bisection (exact), and by the sweep's own rule on its grid (linear).
"$py" - "$tmp/fs.json" >"$tmp/fryba.txt" <<'PY'
import json, sys
import numpy as np
L, EI, m, R = 25.0, 2.5e10, 3760.0, 3000.0
F = (1200 * 25 + 500 + 600 * 25) * 9.81       # W / K (M-3.6a): frame, magnet, body
j = np.arange(1, 80, 2)                        # 1/j^4: the terms past 79 are < 1e-8 of u
w = (j * np.pi / L) ** 2 * np.sqrt(EI / m)
phi = np.sin(j * np.pi / 2)

def peak(v):
    t1, Om = L / v, j * np.pi * v / L
    c = 2 * F / (m * L) / (w ** 2 - Om ** 2)
    t = np.linspace(0, t1, 8001)[:, None]
    q1 = c * (np.sin(Om * t1) - Om / w * np.sin(w * t1))
    dq1 = c * Om * (np.cos(Om * t1) - np.cos(w * t1))
    s = np.linspace(0, 12.5 / v, 4001)[:, None]
    forced = (c * (np.sin(Om * t) - Om / w * np.sin(w * t))) @ phi
    free = (q1 * np.cos(w * s) + dq1 / w * np.sin(w * s)) @ phi
    return max(forced.max(), free.max())

use = lambda v: R * peak(v) / L
grid = np.arange(100, 500 + 1e-9, 10) / 3.6
u = np.array([use(v) for v in grid])
i = int(np.argmax(u > 1))
linear = grid[i - 1] + (1 - u[i - 1]) / (u[i] - u[i - 1]) * (grid[i] - grid[i - 1])
a, b = grid[i - 1], grid[i]                    # use passes at a, fails at b
for _ in range(50):
    c = 0.5 * (a + b)
    a, b = (c, b) if use(c) <= 1 else (a, c)
exact = 0.5 * (a + b)
got = json.load(open(sys.argv[1]))["allowed"][0]["value"]
print(exact, linear, got)
PY
read -r exact linear got <"$tmp/fryba.txt"
echo "Fryba: allowed speed exact $exact m/s, linear on the 10 km/h grid $linear, printed $got"
# the sweep's error is its linear interpolation's (|linear - exact|, the use curve's
# curvature over a 2.78 m/s step) plus the 20 modes' truncation (1/21^4 of u: 0.003 m/s here)
# and the 0.5 ms sampling of the peak (relative (pi v dt / L)^2 / 8 = 3e-6 of u)
check "force on one span: allowed speed within the interpolation error of Fryba's ($got against $exact m/s)" \
	awk -v g="$got" -v e="$exact" -v l="$linear" 'BEGIN { d = g - e; t = l - e; exit !((d < 0 ? -d : d) <= (t < 0 ? -t : t) + 0.01) }'
check "force on one span: allowed speed = the linear crossing on the same grid to 1e-4 ($got against $linear m/s)" \
	awk -v g="$got" -v l="$linear" 'BEGIN { d = g / l - 1; exit !((d < 0 ? -d : d) < 1e-4) }'
check "force on one span: governed by deflection_ratio, said in words" \
	grep -q '^# allowed: run.speed first fails at [0-9.]* m/s ([0-9.]* km/h): deflection_ratio reaches 100 % between 100 m/s (360 km/h) and 102.778 m/s (370 km/h) (M-9.9)$' "$tmp/fs.csv"
check "force on one span: use_deflection_ratio = 3000 elastic_1 / 25 m, every row" "$py" -c "
import csv, sys
rows = [r for r in csv.reader(open('$tmp/fs.csv')) if r and not r[0].startswith('#')]
h = rows[0]; e = h.index('elastic_1 [m]'); u = h.index('use_deflection_ratio [%]')
g = h.index('use_governing [%]')
bad = [r[0] for r in rows[1:] if abs(float(r[u]) / (3000 * abs(float(r[e])) / 25 * 100) - 1) > 1e-8
       or r[g] != r[u]]
sys.exit(bool(bad) or len(rows) != 42)"
check "force on one span: the criteria line gives the limit, SI, and that no column is its value" \
	grep -qx '# criteria: deflection_ratio limit=3000 \[1\] above column=none use=use_deflection_ratio (SI; M-9.7)' "$tmp/fs.csv"

# ---- a resonance band that passes again above it: the default scene ----
"$maglev" sweep "$scene" --speed 300:450:10 --csv "$tmp/d.csv" --json "$tmp/d.json" -q
"$py" - "$tmp/d.csv" >"$tmp/band.txt" <<'PY'
import csv, sys
rows = [r for r in csv.reader(open(sys.argv[1])) if r and not r[0].startswith('#')]
h = rows[0]; v = h.index('run.speed [m/s]'); a = h.index('deck_acc [m/s^2]')
x = [float(r[v]) for r in rows[1:]]; u = [abs(float(r[a])) / 5.0 for r in rows[1:]]
i = next(k for k in range(len(u)) if u[k] > 1)
k = next(k for k in range(i, len(u)) if u[k] <= 1)
lo = x[i - 1] + (1 - u[i - 1]) / (u[i] - u[i - 1]) * (x[i] - x[i - 1])
hi = x[k - 1] + (u[k - 1] - 1) / (u[k - 1] - u[k]) * (x[k] - x[k - 1])
print('%.6g %.6g %d' % (lo, hi, all(w <= 1 for w in u[k:])))
PY
read -r lo hi above <"$tmp/band.txt"
echo "default scene, 300:450:10 km/h: deck_acc fails from $lo to $hi m/s (recomputed from deck_acc)"
check "resonance band: allowed = its lower edge $lo m/s, from |deck_acc| / 5 m/s^2" \
	grep -q "^# allowed: run.speed first fails at $lo m/s ([0-9.]* km/h): deck_acc reaches 100 % between" "$tmp/d.csv"
check "resonance band: the passing windows below and above it, km/h first, SI in brackets" \
	"$py" -c "
import re, sys
l = [x for x in open('$tmp/d.csv') if x.startswith('# passes:')]
m = re.fullmatch(r'# passes: run\.speed 300-(\S+) km/h, (\S+)-450 km/h \(83\.3333-(\S+) m/s, (\S+)-125 m/s\)\n', l[0]) if len(l) == 1 else None
sys.exit(not (m and abs(float(m.group(3)) - $lo) < 1e-3 and abs(float(m.group(4)) - $hi) < 1e-3
  and abs(float(m.group(1)) / 3.6 - $lo) < 1e-3 and abs(float(m.group(2)) / 3.6 - $hi) < 1e-3))"
check "resonance band: it passes again above $hi m/s, and the band says so (not to the last point)" \
	bash -c "[ $above = 1 ] && grep -qx '# fails: deck_acc over run.speed from $lo to $hi m/s ([0-9. to]* km/h)' '$tmp/d.csv' && [ \$(grep -c '^# fails:' '$tmp/d.csv') -eq 1 ]"
# the edges to 1e-3 m/s: the ones recomputed above are printed to 6 digits
check "resonance band: the JSON has it, its edges, the governing criterion, each point's uses" "$py" -c "
import csv, json, sys
d = json.load(open('$tmp/d.json')); al = d['allowed'][0]; b = al['bands']
rows = [r for r in csv.reader(open('$tmp/d.csv')) if r and not r[0].startswith('#')]
col = rows[0].index('use_deck_acc [%]')
same = all(abs(p['use']['deck_acc'] - float(r[col])) < 1e-6 * float(r[col]) for p, r in zip(d['points'], rows[1:]))
sys.exit(not (al['governing'] == 'deck_acc' and al['case'] == 'crossed' and len(b) == 1
  and abs(b[0]['lo'] - $lo) < 1e-3 and abs(b[0]['hi'] - $hi) < 1e-3 and not b[0]['to_last']
  and abs(al['value'] - $lo) < 1e-3 and same and len(d['points']) == 16
  and len(al['passes']) == 2 and abs(al['passes'][0]['lo'] - 300 / 3.6) < 1e-6
  and abs(al['passes'][0]['hi'] - $lo) < 1e-3 and abs(al['passes'][1]['lo'] - $hi) < 1e-3
  and [c['criterion'] for c in d['criteria']] == ['deck_acc', 'body_acc', 'sperling', 'gap_min']))"

# ---- the whole range passes; fails at the first point; contact ----
"$maglev" sweep "$scene" --speed 300:360:20 --csv "$tmp/p.csv" -q
check "passes throughout: allowed >= the range's top, in words" \
	grep -q "^# allowed: run.speed >= 100 m/s (360 km/h), the range's top: every point passes (largest use [0-9.]* %) (M-9.9)$" "$tmp/p.csv"
check "passes throughout: no failing band" grep -qx '# fails: none over run.speed' "$tmp/p.csv"
"$maglev" sweep "$scene" --set 'criteria.deck_acc=1 m/s^2' --speed 300:360:20 --csv "$tmp/f.csv" -q
check "fails at the first point: allowed < the range's bottom, in words" \
	grep -qx "# allowed: run.speed < 83.3333 m/s (300 km/h), the range's bottom: deck_acc fails at the first point and no point passes (M-9.9)" "$tmp/f.csv"
check "fails throughout: no passing window" grep -qx '# passes: none over run.speed' "$tmp/f.csv"
check "fails at the first point: its band from the range's first point to its last" \
	grep -q "^# fails: deck_acc over run.speed from 83.3333 to 100 m/s (300 to 360 km/h), from the range's first point, to the range's last point$" "$tmp/f.csv"
"$maglev" sweep "$tmp/scenes/yau2009-mg1.scene" --speed 300:400:50 --csv "$tmp/y.csv" -q
check "contact (MG-1) fails as its outcome at the point, not interpolated" \
	bash -c "grep -qx \"# allowed: run.speed < 83.3333 m/s (300 km/h), the range's bottom: contact at the first point and no point passes (M-9.9)\" '$tmp/y.csv' && grep -q '^# fails: contact over run.speed from 83.3333 to 111.111 m/s (300 to 400 km/h), at the points' '$tmp/y.csv'"
check "contact: its use cells are empty (not judged)" bash -c \
	"awk -F, '/^[0-9]/ { for (i = NF - 5; i < NF; i++) if (\$i != \"\") bad = 1 } END { exit bad }' '$tmp/y.csv'"

# ---- a key whose failures are at its low end: the gap ----
"$maglev" sweep "$scene" --over vehicle.gap=10:30:5 --set run.speed=430km/h --csv "$tmp/gap.csv" --json "$tmp/gap.json" -q 2>/dev/null
"$py" - "$tmp/gap.csv" >"$tmp/gapedge.txt" <<'PY'
import csv, sys
rows = [r for r in csv.reader(open(sys.argv[1])) if r and not r[0].startswith('#')]
h = rows[0]; x = h.index('vehicle.gap [m]'); g = h.index('gap_min [m]')
# the limit is half the nominal gap here (the '# criteria:' line's per-point limit): use =
# (g0 / 2) / gap_min, failing > 1; the upper edge of the first failing stretch
pts = [(float(r[x]), float(r[x]) / 2 / float(r[g])) for r in rows[1:]]
k = next(i for i, (_, u) in enumerate(pts) if u <= 1)
(x0, u0), (x1, u1) = pts[k - 1], pts[k]
print('%.6g %d' % (x0 + (u0 - 1) / (u0 - u1) * (x1 - x0), k > 0 and pts[0][1] > 1))
PY
read -r gedge gfirst <"$tmp/gapedge.txt"
echo "default scene at 430 km/h over vehicle.gap 10:30:5 mm: passes from $gedge m (recomputed from gap_min)"
check "a gap that fails at its low end: allowed >= where it passes from ($gedge m), not < the bottom" \
	bash -c "[ $gfirst = 1 ] && grep -qx \"# allowed: vehicle.gap >= $gedge m ([0-9.]* mm): gap_min passes from there; below it fails, from the range's bottom (M-9.9)\" '$tmp/gap.csv'"
check "a gap that fails at its low end: its JSON case is 'passes from', the value the edge" \
	"$py" -c "
import json, sys
a = json.load(open('$tmp/gap.json'))['allowed'][0]
sys.exit(not (a['case'] == 'passes from' and abs(a['value'] - $gedge) < 1e-7 and a['governing'] == 'gap_min'
  and len(a['passes']) == 1 and abs(a['passes'][0]['lo'] - $gedge) < 1e-7 and a['passes'][0]['hi'] == 0.03))"

# ---- a coarse step between a reference speed's grid points: a note ----
"$maglev" sweep "$scene" --speed 300:500:50 --csv "$tmp/coarse.csv" -q 2>"$tmp/coarse.err"
"$maglev" sweep "$scene" --speed 370:380:2 --csv "$tmp/fine.csv" -q 2>"$tmp/fine.err"
# the magnets passing span f3 (i = 2) from the file's reference line; zeta_3 = c / (2 m
# omega_3) from the scene's c = 15.4 kN s/m^2 and m = 3.76 t/m (Eq. 1, per-length damping);
# its half-power width 2 zeta v: 4.19 km/h at 374.95 km/h, less than 50, more than 2
"$py" - "$tmp/coarse.csv" >"$tmp/coarse.txt" <<'PY'
import math, sys
ref = [l.split(',') for l in open(sys.argv[1]) if l.startswith('# reference,magnet passing = span f3') and l.split(',')[2] == '2']
f, v = float(ref[0][3]), float(ref[0][5])
zeta = 15.4e3 / (2 * 3760 * 2 * math.pi * f)
print('%.6g %.3g %.3g' % (v, 100 * zeta, 2 * zeta * v))
PY
read -r vref zpct width <"$tmp/coarse.txt"
echo "magnets passing span f3 (i = 2): $vref km/h, zeta $zpct %, half-power width $width km/h"
check "a 50 km/h step over a reference speed ($vref km/h) wider than its resonance ($width km/h): a note names it, in the file and on stderr" \
	bash -c "grep -q \"^# reference speeds between grid points farther apart than their resonance's half-power width 2 zeta v (M-9.9): $vref km/h (magnet passing = span f3, i = 2; zeta $zpct %: width $width km/h, points 350 and 400 km/h); refine the step there\$\" '$tmp/coarse.csv' && grep -q \"^maglev sweep: note: reference speeds between grid points.*$vref km/h.*refine the step there\" '$tmp/coarse.err'"
check "a 2 km/h step about it (finer than $width km/h): no note" \
	bash -c "! grep -q 'reference speeds between grid points' '$tmp/fine.csv' '$tmp/fine.err'"

# ---- merge, --resume ----
for k in 1 2 3; do
	"$maglev" sweep "$scene" --speed 300:450:10 --shard $k/3 --csv "$tmp/s$k.csv" -q
done
check "a shard has the criteria lines but no allowed line (its rows are not the sweep's)" \
	bash -c "grep -q '^# criteria: deck_acc' '$tmp/s1.csv' && ! grep -q '^# allowed:' '$tmp/s1.csv' && ! grep -q '^# fails:' '$tmp/s1.csv'"
"$maglev" merge "$tmp/m.csv" "$tmp/s3.csv" "$tmp/s1.csv" "$tmp/s2.csv"
check "merge regenerates the allowed and fails lines: byte for byte the one-machine file" \
	bash -c "cmp '$tmp/m.csv' '$tmp/d.csv' && grep -q '^# allowed:' '$tmp/m.csv'"
head -n 7 "$tmp/d.csv" >"$tmp/r.csv"
"$maglev" sweep "$scene" --speed 300:450:10 --csv "$tmp/r.csv" --resume -q
check "--resume of a cut file: byte for byte the one-machine file, its allowed line found from kept and new rows" \
	cmp "$tmp/r.csv" "$tmp/d.csv"

# ---- plot: the limit and the failing bands, by pixels ----
"$maglev" sweep "$scene" --speed 100:700:10 --csv "$tmp/full.csv" -q
grep -v '^# criteria:\|^# fails:' "$tmp/full.csv" >"$tmp/bare.csv"
if "$maglev" plot "$tmp/full.csv" --y deck_acc --dpi 100 --out "$tmp/lim.png" >"$tmp/lim.txt" 2>&1 &&
	"$maglev" plot "$tmp/bare.csv" --y deck_acc --dpi 100 --out "$tmp/bare.png" >/dev/null 2>&1; then
	check "plot: says the limit it drew and the bands it shaded" \
		grep -q '^  limits: limit 5 m/s^2: deck_acc (panel 1); failing bands shaded: 2$' "$tmp/lim.txt"
	"$py" - "$tmp/lim.png" "$tmp/bare.png" "$tmp/full.csv" "$(dirname "$0")" >"$tmp/px.txt" <<'PY'
import re, sys
sys.path.insert(0, sys.argv[4])
from png_read import read_png
near = lambda p, c, t: all(abs(p[i] - c[i]) <= t for i in range(3))
RED, SHADE = (204, 26, 26), (249, 222, 222)   # figure_draw.c: the limit, 15 % of the red

def look(path):
    w, h, r = read_png(path)
    lines = [y for y in range(h) if sum(near(p, RED, 40) for p in r[y]) > 0.6 * w]
    runs = []
    if lines:   # a row under the limit, where the curve is above it inside the bands
        y, start = lines[0] + 12, None
        for x in range(w):
            if near(r[y][x], SHADE, 6):
                start = x if start is None else start
                last = x
            elif start is not None and x - last > 3:
                runs.append((start, last)); start = None
        if start is not None:
            runs.append((start, last))
    return lines, runs

lines, runs = look(sys.argv[1])
bare_lines, bare_runs = look(sys.argv[2])
bands = [tuple(map(float, m)) for m in re.findall(
    r'^# fails: deck_acc over run\.speed from \S+ to \S+ m/s \((\S+) to (\S+) km/h\)',
    open(sys.argv[3]).read(), re.M)]
ok = len(runs) == 2 and len(bands) == 2 and not bare_lines and not bare_runs
if ok:   # px per km/h from the distance of the bands' starts (296 km/h); each band's width in
    # px is then that times its km/h to 2 px (its two anti-aliased edges, a pixel each)
    k = (runs[1][0] - runs[0][0]) / (bands[1][0] - bands[0][0])
    err = [abs(runs[i][1] - runs[i][0] + 1 - k * (bands[i][1] - bands[i][0])) for i in range(2)]
    ok = max(err) <= 2
    print('px per km/h %.4f, widths off by %.2f and %.2f px' % (k, err[0], err[1]))
print('ok' if ok else 'bad', lines, runs, bands, bare_lines, bare_runs)
PY
	cat "$tmp/px.txt"
	check "plot: a red limit line and two shaded bands in the proportions of '# fails:' (none without those lines)" \
		grep -q '^ok' "$tmp/px.txt"
else
	skip "plot: the limit and the bands (maglev plot is not built here: $(head -c 200 "$tmp/lim.txt"))"
fi

# ---- plot's defaults on a sweep: the judged results, each with its own limit ----
if "$maglev" plot "$tmp/full.csv" --out "$tmp/def.png" >"$tmp/def.txt" 2>&1; then
	# the '# fails:' lines of 100:700:10: one band per criterion failing (deck_acc twice)
	nb=$(grep -c '^# fails: [a-z_]* over run.speed from' "$tmp/full.csv")
	check_showing "plot of a sweep, no --y: the judged results (the '# criteria:' lines' columns), a panel each, every failing band ($nb) shaded" "$tmp/def.txt" \
		bash -c "grep -q '^  panel 1: deck acceleration' '$tmp/def.txt' && grep -q '^  panel 2: car body acceleration' '$tmp/def.txt' &&
		grep -q '^  panel 3: Sperling W_z' '$tmp/def.txt' && grep -q '^  panel 4: smallest gap' '$tmp/def.txt' &&
		grep -q '^  limits: limit 5 m/s^2: deck_acc (panel 1); limit 1.3 m/s^2: body_acc (panel 2); limit 2.5: sperling_mid (panel 3); limit 7.5 mm: gap_min (panel 4); failing bands shaded: $nb$' '$tmp/def.txt' && [ $nb -ge 4 ]"
	"$maglev" plot "$tmp/full.csv" --y use_deck_acc,use_body_acc,use_sperling --out "$tmp/use.png" >"$tmp/use.txt" 2>&1
	check_showing "plot --y use_...: each 100 % line on its own column's panel, named by it (no labels over each other)" "$tmp/use.txt" \
		grep -q '^  limits: limit 100 %: use_deck_acc (panel 1); limit 100 %: use_body_acc (panel 2); limit 100 %: use_sperling (panel 3); failing bands shaded: ' "$tmp/use.txt"
	"$maglev" plot "$tmp/gap.csv" --out "$tmp/gapplot.png" >"$tmp/gapplot.txt" 2>&1
	check_showing "plot of a gap sweep: gap_min's failing band shaded (its limit is each point's own: no one line)" "$tmp/gapplot.txt" \
		bash -c "grep -q 'failing bands shaded: 1$' '$tmp/gapplot.txt' && ! grep -q 'limit [0-9.]* mm: gap_min' '$tmp/gapplot.txt'"
	"$maglev" sweep "$scene" --speed 300:500:50 --seeds 3 -q --csv "$tmp/sd.csv" 2>/dev/null
	"$maglev" plot "$tmp/sd.csv" --out "$tmp/sd.png" >"$tmp/sd.txt" 2>&1
	check_showing "plot of a sweep --seeds: the judged X_k columns (NAME_char) with NAME's limit in its display unit (gap in mm)" "$tmp/sd.txt" \
		bash -c "grep -q '^  panel 4: smallest gap, characteristic value X_k over the rails \\[mm\\]' '$tmp/sd.txt' && grep -q 'limit 7.5 mm: gap_min_char (panel 4)' '$tmp/sd.txt' && grep -q 'limit 5 m/s^2: deck_acc_char (panel 1)' '$tmp/sd.txt'"
else
	skip "plot's defaults on a sweep (maglev plot is not built here: $(head -c 200 "$tmp/def.txt"))"
fi

# ---- two keys; refusals ----
"$maglev" sweep "$scene" --over vehicle.gap=14:16:1 --speed 360:400:20 --csv "$tmp/x.csv" -q
check "two keys: one allowed line of the speed per gap (3)" \
	test "$(grep -c '^# allowed: at vehicle.gap = 0.01[456] m ([0-9.]* mm): run.speed ' "$tmp/x.csv")" -eq 3
check_refused "--json the same file as --csv" 2 'both name' "$maglev" sweep "$scene" --speed 300:400:50 --csv "$tmp/same" --json "$tmp/same"
"$maglev" sweep "$scene" --speed 300:400:50 --set criteria.deck_acc=none --set criteria.body_acc=none \
	--set criteria.sperling=none --set criteria.gap_min=none --csv "$tmp/none.csv" -q
check "no criterion set: no use column, no criteria, allowed or fails line" \
	bash -c "! grep -q 'use_\|^# criteria:\|^# allowed:\|^# fails:' '$tmp/none.csv'"
check_refused "--json with --shard" 2 'not with --shard' "$maglev" sweep "$scene" --speed 300:400:50 --shard 1/2 --json "$tmp/no.json"
finish
