#!/usr/bin/env bash
# The verdict of a run (docs/model.md sec. 9.7, src/core/include/criteria.def): run's
# table and JSON criteria on a scene that passes (the defaults) and one that fails (the
# deck limit lowered to EN 1990's ballasted 3.5 m/s^2); use % = value / limit computed
# here from the JSON's own results; --strict exits 6 only when failing; none turns a
# criterion off; a bad limit is refused with scene:line: key; every vehicle model.
# usage: test_criteria.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
command -v "$py" >/dev/null || py=python3
mkdir "$tmp/scenes"
cp scenes/default.scene "$tmp/scenes/"
scene=$tmp/scenes/default.scene

# use % of each criterion recomputed from the JSON's results (peaks, comfort, spans)
uses_check() { # JSON WANT_PASS: every use % = value/limit (limit/value for a lower bound)
	"$py" - "$1" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); want = sys.argv[2] == "true"
h0 = 0.015
spans = d["spans"]
own = {  # the governing value from the results themselves
    "deck_acc": max((abs(s["deck_acc"]) for s in spans if s["deck_acc"] is not None)),
    "body_acc": abs(d["peaks"]["body_acc"]["value"]) if "body_acc" in d["peaks"] else None,
    "sperling": d["comfort"]["sperling"][0],
    "gap_min": d["peaks"]["gap_min"]["value"],
}
lim = {"deck_acc": 5.0 if want else 3.5, "body_acc": 1.3, "sperling": 2.5, "gap_min": 0.5 * h0}
crit = {c["criterion"]: c for c in d["criteria"]}
bad = []
for k, v in own.items():
    c = crit[k]
    use = 100 * (lim[k] / v if k == "gap_min" else v / lim[k])
    if abs(abs(c["value"]) - abs(v)) > 1e-6 * abs(v) or abs(c["limit"] - lim[k]) > 1e-9 * lim[k] \
       or abs(c["use"] - use) > 1e-5 * use or c["pass"] != (use <= 100):
        bad.append((k, c, use))
gov = max((c for c in d["criteria"] if c["use"] is not None), key=lambda c: c["use"])
if d["verdict"]["governing"] != gov["criterion"] or d["verdict"]["pass"] != want:
    bad.append(("verdict", d["verdict"]))
for c in ("current_max", "voltage_max", "deflection_ratio", "mid_moment_max", "wk_rms"):
    if crit[c]["limit"] is not None or crit[c]["pass"] is not None:
        bad.append((c, crit[c]))
print(bad)
sys.exit(1 if bad else 0)
PY
}

not_grep() { ! grep "$@"; }

# ---- the default scene passes ----
exit_code 0 "$maglev" run "$scene" --json "$tmp/pass.json"
cp "$tmp/out" "$tmp/pass.txt"
check "default: exit 0" test -s "$tmp/pass.txt"
check "default: a verdict table" grep -q '^verdict (\[criteria\]' "$tmp/pass.txt"
check "default: deck_acc passes at 5 m/s^2" \
	grep -Eq '^  deck_acc +-?[0-9.]+ m/s\^2 +5.0000 m/s\^2 +[0-9.]+  pass  span [0-9]+ +t [0-9.]+ s, x [0-9.]+ m$' \
	"$tmp/pass.txt"
check "default: body_acc with its EN 1990 comfort level" \
	grep -Eq '^  body_acc .* pass  car 1 .* (very good|good|acceptable) comfort$' "$tmp/pass.txt"
check "default: current has no limit set" grep -Eq '^  current_max .*no limit set +- +- ' "$tmp/pass.txt"
check "default: wk_rms shows its ISO 2631-1 band" grep -Eq '^  wk_rms .*uncomfortable$' "$tmp/pass.txt"
check "default: each limit's source under the table, a criterion a line (criteria.def)" bash -c \
	"grep -qx \"  limits' sources (defaults of maglev params, unless the scene sets them):\" '$tmp/pass.txt' &&
	grep -qx '    deck_acc          EN 1990 A2.4.4.2.1 (direct fastened), illustrative' '$tmp/pass.txt' &&
	grep -qx '    body_acc          EN 1990 A2.4.4.3 (good comfort)' '$tmp/pass.txt' &&
	grep -qx '    gap_min           share of h0, illustrative' '$tmp/pass.txt'"
check "default: the governing line says pass" grep -Eq '^  governing: [a-z_]+ at [0-9.]+ % of its limit .*: pass$' "$tmp/pass.txt"
check "default: JSON use % = value/limit from its own results, pass" uses_check "$tmp/pass.json" true
check "default --strict: exit 0 (nothing failed)" exit_code 0 "$maglev" run "$scene" --strict --quiet

# ---- the deck limit lowered to the ballasted 3.5 m/s^2 fails ----
exit_code 0 "$maglev" run "$scene" --set criteria.deck_acc=3.5m/s^2 --json "$tmp/fail.json"
cp "$tmp/out" "$tmp/fail.txt"
check "3.5 m/s^2: a failed criterion alone still exits 0" test -s "$tmp/fail.txt"
check "3.5 m/s^2: deck_acc FAIL" grep -Eq '^  deck_acc .* 3.5000 m/s\^2 +1[0-9][0-9].[0-9]  FAIL  span ' "$tmp/fail.txt"
check "3.5 m/s^2: governing deck_acc, FAIL" grep -Eq '^  governing: deck_acc at 1[0-9][0-9].[0-9] % .*: FAIL$' "$tmp/fail.txt"
check "3.5 m/s^2: JSON use % = value/limit, verdict fails" uses_check "$tmp/fail.json" false
check "3.5 m/s^2 --strict: exit 6" exit_code 6 "$maglev" run "$scene" --set criteria.deck_acc=3.5 --strict --quiet
check "3.5 m/s^2 --strict --quiet: stdout empty, stderr says what failed" bash -c \
	"! test -s '$tmp/out' && grep -Eqx 'maglev run: --strict: deck_acc failed, 1[0-9][0-9].[0-9] % of its limit, span [0-9]+' '$tmp/err'"

# ---- none turns a criterion off ----
"$maglev" run "$scene" --set criteria.gap_min=none --set criteria.deck_acc=3.5 --strict \
	--json "$tmp/none.json" >"$tmp/none.txt"
check "gap_min=none: no limit set" grep -Eq '^  gap_min .*no limit set +- +- ' "$tmp/none.txt"
check "gap_min=none: JSON limit and pass null" "$py" -c "
import json,sys; c={c['criterion']:c for c in json.load(open('$tmp/none.json'))['criteria']}
sys.exit(not (c['gap_min']['limit'] is None and c['gap_min']['pass'] is None))"
check "every limit none: --strict exits 0 and nothing governs" exit_code 0 "$maglev" run "$scene" \
	--set criteria.deck_acc=none --set criteria.body_acc=none --set criteria.sperling=none \
	--set criteria.gap_min=none --set criteria.deck_acc=3.5 --set criteria.deck_acc=none --strict
check "every limit none: governing none" grep -q '^  governing: none (no limit set)$' "$tmp/out"
check "maglev params lists criteria.deck_acc with its unit and source" \
	sh -c "'$maglev' params | grep -Eq '^criteria.deck_acc +5 m/s\^2 +m/s\^2 .*or none .*EN 1990 A2.4.4.2.1'"
check "maglev params lists criteria.gap_min as a share (%)" \
	sh -c "'$maglev' params | grep -Eq '^criteria.gap_min +50 % +1 '"

# ---- a bad limit is refused with scene:line: key ----
printf '\n[criteria]\ndeck_acc = -1\nbody_acc = 3 mm\n' >>"$scene"
line=$(grep -n '^deck_acc = -1' "$scene" | cut -d: -f1)
check_refused "criteria.deck_acc = -1" 2 "default.scene:$line: criteria.deck_acc: must be > 0" \
	"$maglev" run "$scene"
check "criteria.body_acc = 3 mm: its line and key" grep -q "default.scene:$((line + 1)): criteria.body_acc: " "$tmp/err"
cp scenes/default.scene "$scene"

# ---- a run that did not complete has no verdict: its outcome is the result ----
cp scenes/yau2009-mg1.scene "$tmp/scenes/"
exit_code 3 "$maglev" run "$tmp/scenes/yau2009-mg1.scene" --strict --json "$tmp/contact.json"
check "contact (the paper's MG-1 gains): --strict keeps exit 3" test -s "$tmp/out"
check "contact: verdict none, said" grep -q '^verdict: none, the run did not complete' "$tmp/out"
check "contact: JSON criteria empty, verdict pass null" "$py" -c "
import json,sys; d=json.load(open('$tmp/contact.json'))
sys.exit(not (d['criteria'] == [] and d['verdict']['pass'] is None))"

# ---- every vehicle model: a criterion whose result the model lacks is absent ----
for m in ems force mass sprung; do
	"$maglev" run "$scene" --set run.speed=300km/h --set vehicle.model=$m --json "$tmp/$m.json" >"$tmp/$m.txt"
	check "$m: each criterion's row present exactly when its result is in the JSON" "$py" -c "
import json,sys; d=json.load(open('$tmp/$m.json')); names={c['criterion'] for c in d['criteria']}
has={'deck_acc': True, 'deflection_ratio': True, 'mid_moment_max': True,
     'body_acc': 'body_acc' in d['peaks'], 'gap_min': 'gap_min' in d['peaks'],
     'current_max': 'current_max' in d['peaks'], 'voltage_max': 'voltage_max' in d['peaks'],
     'sperling': bool(d.get('comfort')) and d['comfort'].get('sperling', [None])[0] is not None,
     'wk_rms': bool(d.get('comfort')) and d['comfort'].get('wk_rms', [None])[0] is not None}
want={k for k,v in has.items() if v}; print(sorted(names ^ want)); sys.exit(names != want)"
done
check "force: no body criterion in the table" not_grep -Eq '^  (body_acc|sperling|gap_min) ' "$tmp/force.txt"
check "force: the deck criterion is judged" grep -Eq '^  deck_acc .* pass ' "$tmp/force.txt"
finish
