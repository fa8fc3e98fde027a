#!/usr/bin/env bash
# Statistics over rails, maglev run --seeds N (docs/model.md sec. 9.8): the statistics
# printed are those computed here from N separate runs (--set irregularity.seed=...);
# --jobs 1 and --jobs 2 give the same bytes; the refusals (a rail that is not random, N
# out of range); n = 2 has no characteristic value and is judged on the largest; and the
# ensemble variance of the contact force of a linear case (vehicle.model = mass on a rigid
# span) at a fixed time against its exact value from docs/model.md's equations.
# usage: test_seeds.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
cp scenes/default.scene "$tmp/"
scene=$tmp/default.scene
have_scipy=1
"$py" -c 'import numpy, scipy' 2>/dev/null || have_scipy=0

# ---- the statistics of N = 5 rails are those of 5 separate runs ----
n=5
exit_code 0 "$maglev" run "$scene" --seeds $n --json "$tmp/seeds.json"
cp "$tmp/out" "$tmp/seeds.txt"
check "--seeds 5: exit 0, a statistics table" grep -q '^  result  *taken  *unit  *mean  *sd  *largest  *X_k$' "$tmp/seeds.txt"
check "--seeds 5: the seeds said" grep -q '^rails      5: irregularity.seed 2009 to 2013 (M-4.3), 5 completed$' "$tmp/seeds.txt"
check "--seeds 5: k_n and its source said" grep -q '^  k_n = 2.3353 for n = 5: EN 1990:2002 Annex D, D7.2, Table D1 (V_X unknown)' "$tmp/seeds.txt"
check "--seeds 5: the verdict is on the characteristic values" \
	grep -q '^verdict on the characteristic values X_k of 5 rails (k_n = 2.3353)' "$tmp/seeds.txt"
for k in $(seq 0 $((n - 1))); do
	"$maglev" run "$scene" --set irregularity.seed=$((2009 + k)) --json "$tmp/one$k.json" -q
done
if [ $have_scipy = 1 ]; then
	check_showing "--seeds 5: mean, sd (n - 1), largest, X_k and the verdict of body_acc, gap_min, deck_acc, sperling_mid, wk_front, current_max, mid_moment_max equal those of 5 runs" \
		"$tmp/stats_check" sh -c "'$py' - '$tmp' $n >'$tmp/stats_check' 2>&1 <<'PY'
import json, math, sys
from scipy.stats import t
tmp, n = sys.argv[1], int(sys.argv[2])
ens = json.load(open(tmp + '/seeds.json'))
runs = [json.load(open('%s/one%d.json' % (tmp, k))) for k in range(n)]
# each result's governing value of one run, from that run's own JSON
own = {
    'body_acc': (lambda d: abs(d['peaks']['body_acc']['value']), False),
    'gap_min': (lambda d: d['peaks']['gap_min']['value'], True),
    'current_max': (lambda d: d['peaks']['current_max']['value'], False),
    'deck_acc': (lambda d: max(abs(s['deck_acc']) for s in d['spans']), False),
    'mid_moment_max': (lambda d: max(s['mid_moment_max'] for s in d['spans']), False),
    'sperling_mid': (lambda d: d['comfort']['sperling'][0], False),
    'wk_front': (lambda d: d['comfort']['wk_rms'][1], False),
}
bad = []
kn = t.ppf(0.95, n - 1) * math.sqrt(1 + 1 / n)
if abs(ens['statistics']['k_n'] - kn) > 1e-8 * kn:
    bad.append(('k_n', ens['statistics']['k_n'], kn))
for name, (get, lower) in own.items():
    x = [get(d) for d in runs]
    m = sum(x) / n
    s = math.sqrt(sum((v - m) ** 2 for v in x) / (n - 1))
    want = {'mean': m, 'sd': s, 'max': min(x) if lower else max(x),
            'characteristic': m - kn * s if lower else m + kn * s}
    got = ens['statistics']['results'][name]
    for k, w in want.items():
        if abs(got[k] - w) > 1e-7 * (abs(w) + abs(m)):
            bad.append((name, k, got[k], w))
    print(name, {k: '%.6g' % w for k, w in want.items()})
crit = {c['criterion']: c for c in ens['criteria']}
for name, res in (('deck_acc', 'deck_acc'), ('body_acc', 'body_acc'), ('gap_min', 'gap_min'), ('sperling', 'sperling_mid')):
    c, want = crit[name], ens['statistics']['results'][res]['characteristic']
    use = 100 * (c['limit'] / want if name == 'gap_min' else want / c['limit'])
    if abs(c['value'] - want) > 1e-9 * abs(want) or abs(c['use'] - use) > 1e-6 * use:
        bad.append(('criterion', name, c['value'], want, c['use'], use))
print(bad)
sys.exit(1 if bad else 0)
PY"
else
	skip "--seeds 5 against 5 runs (no numpy/scipy for /usr/bin/python3)"
fi
mean=$("$py" -c "import json; print('%.4f' % json.load(open('$tmp/seeds.json'))['statistics']['results']['body_acc']['mean'])")
check "--seeds 5: the text's body_acc mean is the JSON's in m/s^2 ($mean)" \
	grep -Eq "^  car body acceleration +max \|\.\| +m/s\^2 +$mean " "$tmp/seeds.txt"

# ---- the same numbers whatever --jobs ----
for j in 1 2; do
	"$maglev" run "$scene" --seeds 20 --jobs $j --json "$tmp/j$j.json" --csv "$tmp/j$j.csv" \
		--every 25 >"$tmp/j$j.txt"
	grep -v '^wall ' "$tmp/j$j.txt" >"$tmp/j$j.text"
done
check "--seeds 20: --jobs 1 and --jobs 2 write the same JSON" cmp "$tmp/j1.json" "$tmp/j2.json"
check "--seeds 20: --jobs 1 and --jobs 2 write the same CSV" cmp "$tmp/j1.csv" "$tmp/j2.csv"
check "--seeds 20: --jobs 1 and --jobs 2 print the same text (but the wall line)" \
	cmp "$tmp/j1.text" "$tmp/j2.text"
check "--seeds 20 --jobs 2: two threads said" grep -q '^wall .* on 2 threads$' "$tmp/j2.txt"
check "--seeds 20: the CSV has NAME_mean, NAME_sd columns" \
	sh -c "head -1 '$tmp/j1.csv' | grep -q '^t \[s\],x_front \[m\],body_heave_mean \[m\],body_heave_sd \[m\],'"
check "--seeds 20: the CSV's footer names the seeds" \
	grep -q '^# seeds: irregularity.seed 2009 to 2028, 20 rails, 20 completed' "$tmp/j1.csv"

# ---- plot: a --seeds column drawn as its mean with a shaded +-sd band ----
check "plot of run --seeds' CSV, --y body_acc: its mean, the band said" sh -c "
	'$maglev' plot '$tmp/j1.csv' --y body_acc --out '$tmp/j1.png' >'$tmp/plot.out' &&
	grep -q '^  panel 1: car body acceleration, mean over the rails \[m/s^2\]' '$tmp/plot.out' &&
	grep -q '^  note: shaded: the mean ± one standard deviation over the rails' '$tmp/plot.out' &&
	test -s '$tmp/j1.png'"

# ---- refusals ----
awk 'BEGIN { printf "x [m],r [mm]\n"; for (i = 0; i <= 4000; i++) printf "%.1f,0\n", i / 10 }' >"$tmp/rail.csv"
for p in bump step file; do
	check_refused "--seeds with irregularity.profile = $p" 2 "irregularity.profile = $p is not random" \
		"$maglev" run "$scene" --set irregularity.profile=$p --set "irregularity.file=$tmp/rail.csv" --seeds 4
done
check_refused "--seeds without an irregularity" 2 "no rail irregularity" \
	"$maglev" run "$scene" --set irregularity.enabled=false --seeds 4
for bad_n in 0 1 100001 x 3.5 -4; do
	check_refused "--seeds $bad_n" 2 "--seeds: must be a whole number of rails 2..100000 (got $bad_n)" \
		"$maglev" run "$scene" --seeds "$bad_n"
done
check_refused "--jobs 0" 2 "--jobs" "$maglev" run "$scene" --seeds 3 --jobs 0

# ---- rails that do not complete: named, no verdict, the outcome's exit ----
cp scenes/yau2009-mg1.scene "$tmp/"
exit_code 3 "$maglev" run "$tmp/yau2009-mg1.scene" --seeds 3 --json "$tmp/mg1.json" --csv "$tmp/mg1.csv"
check "--seeds 3 of the paper's MG-1 (contact on every rail): exit 3" test -s "$tmp/out"
check "--seeds 3 of MG-1: 0 completed, each rail's contact named" sh -c "
	grep -q '^rails      3: irregularity.seed 2009 to 2011 (M-4.3), 0 completed$' '$tmp/out' &&
	test \$(grep -c '^  seed 20[01][0-9]: CONTACT: ' '$tmp/out') = 3"
check "--seeds 3 of MG-1: no verdict" grep -q '^verdict: none, the run did not complete' "$tmp/out"
check "--seeds 3 of MG-1: JSON rails contact, verdict null, statistics of none" "$py" -c "
import json, sys
d = json.load(open('$tmp/mg1.json')); s = d['statistics']
ok = [r['outcome'] for r in d['rails']] == ['contact'] * 3 and d['verdict']['pass'] is None
ok = ok and s['seeds']['completed'] == 0 and s['results']['body_acc']['mean'] is None
sys.exit(not ok)"
check "--seeds 3 of MG-1: the CSV's header and footer, no rows, the first contact" sh -c "
	grep -q '^# outcome: CONTACT: magnet 1 touched the rail at t = 0.3854 s' '$tmp/mg1.csv' &&
	test \$(grep -vc '^#' '$tmp/mg1.csv') = 1"

# ---- n = 2: no characteristic value, judged on the largest ----
exit_code 0 "$maglev" run "$scene" --seeds 2 --json "$tmp/two.json"
check "--seeds 2: no X_k, said" grep -q 'no X_k for n = 2: EN 1990 Table D1 starts at n = 3; judged on the largest' "$tmp/out"
check "--seeds 2: JSON characteristic and k_n null, criteria on the largest" "$py" -c "
import json, sys
d = json.load(open('$tmp/two.json')); s = d['statistics']; r = s['results']
c = {c['criterion']: c for c in d['criteria']}
ok = s['k_n'] is None and s['judged_on'] == 'max' and r['body_acc']['characteristic'] is None
ok = ok and c['gap_min']['value'] == r['gap_min']['max'] and c['body_acc']['value'] == r['body_acc']['max']
sys.exit(not ok)"

# ---- sweep --seeds: a point's row is run --seeds' statistics; resume, shards, merge, note ----
sw="sweep $scene --speed 300:400:50 --seeds 5 -q"
# shellcheck disable=SC2086
"$maglev" $sw --jobs 1 --csv "$tmp/sw1.csv"
# shellcheck disable=SC2086
"$maglev" $sw --jobs 2 --csv "$tmp/sw2.csv"
check "sweep --seeds 5: --jobs 1 and --jobs 2 write the same file" cmp "$tmp/sw1.csv" "$tmp/sw2.csv"
check "sweep --seeds 5: NAME_mean, _sd, _max, _char columns" \
	sh -c "head -1 '$tmp/sw1.csv' | grep -q ',event_span,rails_completed,rails_failing,body_acc_mean \[m/s^2\],body_acc_sd \[m/s^2\],body_acc_max \[m/s^2\],body_acc_char \[m/s^2\],'"
check "sweep --seeds 5: the identity line says seeds=5" \
	grep -q '^# maglev sweep runs=3 shard=1/1 id=[0-9a-f]* params=[0-9a-f]* over=run.speed=300:400:50_km/h seeds=5 scene=' "$tmp/sw1.csv"
check_showing "sweep --seeds 5: the 400 km/h row's body_acc, gap_min, deck_acc, sperling_mid statistics are run --seeds 5's" \
	"$tmp/sw_check" sh -c "'$py' - '$tmp' >'$tmp/sw_check' 2>&1 <<'PY'
import csv, json, math, sys
tmp = sys.argv[1]
rows = list(csv.DictReader(l for l in open(tmp + '/sw1.csv') if not l.startswith('#')))
row = [r for r in rows if abs(float(r['run.speed [m/s]']) - 400 / 3.6) < 1e-9][0]
res = json.load(open(tmp + '/seeds.json'))['statistics']['results']
bad = []
for name in ('body_acc', 'gap_min', 'deck_acc', 'sperling_mid', 'current_max'):
    for part, key in (('mean', 'mean'), ('sd', 'sd'), ('max', 'max'), ('char', 'characteristic')):
        col = [c for c in row if c.split(' ')[0] == name + '_' + part][0]
        got, want = float(row[col]), res[name][key]
        digits = 5 if name.startswith('sperling') else 9  # the column's significant digits
        tol = 0.51 * 10 ** (math.floor(math.log10(abs(want))) - digits + 1) + 1e-8 * abs(want)
        if abs(got - want) > tol:
            bad.append((name, part, got, want))
print(bad, row['rails_completed'])
sys.exit(1 if bad or row['rails_completed'] != '5' else 0)
PY"
check "plot of sweep --seeds' CSV, --y deck_acc: its mean with a band" sh -c "
	'$maglev' plot '$tmp/sw1.csv' --y deck_acc --out '$tmp/sw1.png' >'$tmp/plot.out' &&
	grep -q 'deck acceleration, largest span (EN 1990 band), mean over the rails' '$tmp/plot.out' &&
	grep -q '^  note: shaded: the mean ± one standard deviation' '$tmp/plot.out'"
# shellcheck disable=SC2086
"$maglev" $sw --shard 1/2 --csv "$tmp/sh1.csv"
# shellcheck disable=SC2086
"$maglev" $sw --shard 2/2 --csv "$tmp/sh2.csv"
"$maglev" merge "$tmp/merged.csv" "$tmp/sh2.csv" "$tmp/sh1.csv"
check "sweep --seeds 5: two shards merged are the one-machine file byte for byte" cmp "$tmp/merged.csv" "$tmp/sw1.csv"
head -3 "$tmp/sw1.csv" >"$tmp/cut.csv" # the header, the identity line, one row
# shellcheck disable=SC2086
"$maglev" $sw --csv "$tmp/cut.csv" --resume
check "sweep --seeds 5 --resume: a cut file completed is the whole file" cmp "$tmp/cut.csv" "$tmp/sw1.csv"
head -3 "$tmp/sw1.csv" >"$tmp/cut.csv"
check_refused "sweep --seeds 4 --resume of a --seeds 5 file" 2 "written by another sweep" \
	"$maglev" sweep "$scene" --speed 300:400:50 --seeds 4 -q --csv "$tmp/cut.csv" --resume
"$maglev" sweep "$scene" --over criteria.deck_acc=3:5:1 --seeds 3 -q --csv "$tmp/note.csv" 2>"$tmp/note.err"
check "sweep --seeds 3 over a key that changes nothing: the note, on the means" \
	grep -q '^# note: criteria.deck_acc changes none of the accelerations, comfort and deck results by more than 0.1 % (at most 0 %, body_acc_mean)$' "$tmp/note.csv"
check_refused "sweep --seeds with irregularity.profile = bump" 2 "irregularity.profile = bump is not random" \
	"$maglev" sweep "$scene" --speed 300:400:50 --set irregularity.profile=bump --seeds 3
check_refused "sweep --seeds 1" 2 "maglev sweep: --seeds: must be a whole number of rails 2..100000 (got 1)" \
	"$maglev" sweep "$scene" --speed 300:400:50 --seeds 1

# ---- the ensemble variance of a linear case against its exact value ----
# vehicle.model = mass (M-3.6b) on its damped contact (M-3.6e, c_c auto = sqrt(k_c M/2)) over
# one span made rigid (EI 1e14: 4000 times the default), no settlement, 20 m/s: the contact
# force of load 1 responds to the rail alone, G = -M w^2 Z/(Z - M w^2) r at w = W v, with
# Z = k_c (1 + 2 i w tau)/(1 + i w tau), tau = c_c/k_c.  With random phases its variance at a
# time past the taper (x = v t = 16 and 18 m > 5 m, the contact's ringing gone in 0.1 s) is
# sum_i a_i^2 E_W|H(W v)|^2 / 2, the mean over the log-uniform W_i of each sub-band by
# Gauss-Legendre in ln W; the sample variance's standard error is exact too, from the
# fourth moment of a sum of random-phase cosines:
#   E X^4 = 3/8 sum_i a_i^4 E|H|^4 + 3/4 ((sum m_i)^2 - sum m_i^2),  m_i = a_i^2 E|H|^2,
#   Var s^2 = E X^4 / N - sigma^4 (N - 3)/(N (N - 1)).
lin="--set vehicle.model=mass --set guideway.ei=1e14 --set settlement.profile=none --set guideway.spans=1 --set run.speed=20 --set run.t_end=0.9"
N=1000
# shellcheck disable=SC2086
"$maglev" run "$scene" $lin --seeds $N --every 100 --csv "$tmp/lin.csv" -q
if [ $have_scipy = 1 ]; then
	check_showing "mass on a rigid span, N = $N rails: the force_1_sd of the CSV at t = 0.8 and 0.9 s within 4 standard errors of the exact ensemble variance" \
		"$tmp/var_check" sh -c "'$py' - '$tmp/lin.csv' $N >'$tmp/var_check' 2>&1 <<'PY'
import csv, math, sys
import numpy as np
from scipy.integrate import quad
path, N = sys.argv[1], int(sys.argv[2])
Av, Wr, Wc = 1.5e-7, 2.06e-6, 0.825       # M-4.1
lmin, lmax, nw = 1.0, 80.0, 256           # M-4.2, M-4.3
v, kc, g = 20.0, 1e9, 9.81
M = (34000.0 + 15000.0) * g / (8 * g)     # M-3.6b: W/(K g), W the EMS car's weight
cc = math.sqrt(kc * M / 2)                # M-3.6e, auto
tau = cc / kc
S = lambda W: Av * Wc ** 2 / ((W ** 2 + Wr ** 2) * (W ** 2 + Wc ** 2))
edges = np.exp(np.linspace(math.log(2 * math.pi / lmax), math.log(2 * math.pi / lmin), nw + 1))
xg, wg = np.polynomial.legendre.leggauss(24)
def H2(W):
    w = W * v
    Z = kc * (1 + 2j * w * tau) / (1 + 1j * w * tau)
    return np.abs(M * w ** 2 * Z / (Z - M * w ** 2)) ** 2
m2, m4 = [], []
for lo, hi in zip(edges[:-1], edges[1:]):
    a2 = 2 * quad(S, lo, hi, epsabs=0, epsrel=1e-12)[0]
    u = 0.5 * (math.log(lo) + math.log(hi)) + 0.5 * (math.log(hi) - math.log(lo)) * xg
    h2 = H2(np.exp(u))
    m2.append(a2 * np.sum(wg * h2) / 2)
    m4.append(a2 ** 2 * np.sum(wg * h2 ** 2) / 2)
m2, m4 = np.array(m2), np.array(m4)
var = m2.sum() / 2
mu4 = 3 / 8 * m4.sum() + 3 / 4 * (m2.sum() ** 2 - (m2 ** 2).sum())
se = math.sqrt(mu4 / N - var ** 2 * (N - 3) / (N * (N - 1)))
rows = [r for r in csv.reader(l for l in open(path) if not l.startswith('#'))]
col = rows[0].index('force_1_sd [N]')
found = fails = 0
for r in rows[1:]:
    if min(abs(float(r[0]) - 0.8), abs(float(r[0]) - 0.9)) < 1e-9:
        s2 = float(r[col]) ** 2
        off = (s2 - var) / se
        print('t %s s: sd exact %.2f N, measured %.2f N; variance %.5g vs %.5g N^2, standard error %.3g (%.2f %%), %+.2f se'
              % (r[0], math.sqrt(var), math.sqrt(s2), var, s2, se, 100 * se / var, off))
        found += 1
        fails += abs(off) > 4
sys.exit(0 if found == 2 and fails == 0 else 1)
PY"
	comment <"$tmp/var_check"
else
	skip "ensemble variance against its exact value (no numpy/scipy for /usr/bin/python3)"
fi
# ---- the rails failing on their own (M-9.8): run --seeds and a sweep --seeds's column ----
"$maglev" run "$scene" --set run.speed=430km/h --seeds 20 --json "$tmp/f20.json" >"$tmp/f20.txt"
"$maglev" sweep "$scene" --speed 420:430:10 --seeds 20 -q --csv "$tmp/f20.csv"
# each of the 20 rails run alone: its own verdict's failing criteria, from its JSON
check_showing "run --seeds 20 at 430 km/h: per criterion the rails failing on their own and their seeds, as each rail run alone says (text, JSON, the sweep's rails_failing)" \
	"$tmp/f20_check" sh -c "'$py' - '$tmp' '$maglev' '$scene' >'$tmp/f20_check' 2>&1 <<'PY'
import csv, json, re, subprocess, sys
tmp, maglev, scene = sys.argv[1:4]
d = json.load(open(tmp + '/f20.json')); s0 = d['statistics']['seeds']['first']
fail = {}; anyfail = 0
for k in range(20):
    subprocess.run([maglev, 'run', scene, '--set', 'run.speed=430km/h', '--set',
                    'irregularity.seed=%d' % (s0 + k), '--json', tmp + '/one.json', '-q'], check=True)
    crit = json.load(open(tmp + '/one.json'))['criteria']
    bad = [c['criterion'] for c in crit if c.get('use') is not None and c['use'] > 100]
    anyfail += bool(bad)
    for c in bad:
        fail.setdefault(c, []).append(s0 + k)
got = {c: v['seeds'] for c, v in d['rails_failing'].items() if v['count']}
counts = all(v['count'] == len(fail.get(c, [])) and v['of'] == 20 for c, v in d['rails_failing'].items())
text = open(tmp + '/f20.txt').read()
lines = all(re.search(r'^    %s +%d of 20 rails: seeds %s$' % (c, len(v), ', '.join(map(str, v))), text, re.M)
            for c, v in fail.items())
rows = list(csv.DictReader(l for l in open(tmp + '/f20.csv') if not l.startswith('#')))
col = rows[-1]['rails_failing']
print('alone:', fail, 'any', anyfail, '| json:', got, '| sweep row:', col)
sys.exit(not (got == fail and counts and lines and fail and col == str(anyfail)))
PY"
check_showing "run --seeds: the gap_min line of the example (2 of 20: seeds 2019, 2024)" "$tmp/f20.txt" \
	grep -qx '    gap_min           2 of 20 rails: seeds 2019, 2024' "$tmp/f20.txt"
"$maglev" run "$scene" --set run.speed=430km/h >"$tmp/one.txt"
check_showing "a single-rail run's verdict says one rail is one sample, and points to --seeds" "$tmp/one.txt" \
	grep -q '^  one rail (irregularity.seed [0-9]*) is one sample of the random rails: maglev run --seeds N judges X_k over N rails (M-9.8)$' "$tmp/one.txt"
check_showing "run --seeds's verdict has no such line (it judges X_k)" "$tmp/f20.txt" \
	bash -c "! grep -q 'is one sample of the random rails' '$tmp/f20.txt'"

finish
