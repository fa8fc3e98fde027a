#!/bin/bash
# Trains and girders from the command line (docs/model.md sec. 3.4, 6.5):
# what is refused before a run (with the key and the reason), what `maglev
# modes` prints and writes, the per-car outputs of run and sweep.
# usage: test_girders_cli.sh MAGLEV
. "$(dirname "$0")/lib.sh"
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# refused: exit 2, the key and what is wrong, nothing run
refused() { # DESCRIPTION PATTERN --set ...
	local what=$1 pattern=$2
	shift 2
	if refused_by 2 "$pattern" "$maglev" check scenes/default.scene "$@"; then
		ok "$what: refused with '$pattern'"
	else
		bad "$what: expected exit 2 and '$pattern'" "$tmp/err"
	fi
}
refused "0 cars" "train.cars: must be >= 1" --set train.cars=0
refused "continuous past the spans" "guideway.continuous: a girder cannot have more spans than the route's N = 12" \
	--set guideway.continuous=13
refused "a negative stiffness" "guideway.support_stiffness: value number 2: must be >= 0" \
	--set "guideway.support_stiffness=rigid,-5MN/m"
refused "a mechanism" "girder 1 (span 1) rests on 0 supports of nonzero stiffness: it is a mechanism" \
	--set guideway.support_stiffness=0
refused "one support holding a girder" "girder 2 (spans 3-4) rests on 1 support" \
	--set guideway.continuous=2 --set "guideway.support_stiffness=rigid,rigid,rigid,0,0,rigid,rigid,rigid,rigid,rigid,rigid,rigid,rigid"
refused "span list of the wrong length" "guideway.span_lengths: needs N = 12 values, one per span, or none (got 3)" \
	--set "guideway.span_lengths=25,25,30"
refused "stiffness list of the wrong length" "guideway.support_stiffness: needs one value for every support or N+1 = 13 values (got 2)" \
	--set "guideway.support_stiffness=rigid,2000MN/m"
refused "too many magnets in a train" "train.cars: 16 cars of 64 magnets are 1024 magnets, more than 256" \
	--set train.cars=16 --set vehicle.magnets=64
refused "too many girder modes" "guideway.modes: 200 modes per span on girders of 12 spans are 2400 modes a girder" \
	--set guideway.continuous=12 --set guideway.modes=200
refused "a negative car gap" "train.car_gap: must be >= 0" --set train.car_gap=-1m

# the same in a scene file: scene:line: key: what
cat >"$tmp/bad.scene" <<'EOF'
[guideway]
spans = 4
continuous = 2
support_stiffness = rigid, 0, 0, 0, rigid
EOF
"$maglev" check "$tmp/bad.scene" >/dev/null 2>"$tmp/err"
check "a mechanism in a scene file: exit 2" test $? -eq 2
check "a mechanism in a scene file: file, line and key" \
	grep -q "bad.scene:4: guideway.support_stiffness: girder 1 (spans 1-2) rests on 1 support" "$tmp/err"

# modes: the two-span girder's frequencies (test_girder derives them)
"$maglev" modes default --set guideway.continuous=2 --set guideway.modes=2 --csv "$tmp/modes.csv" \
	>"$tmp/modes.txt" 2>"$tmp/err"
check "modes: exit 0" test $? -eq 0
check "modes --csv: says what it wrote" grep -qx "csv: $tmp/modes.csv (the mode shapes of 6 girders)" "$tmp/modes.txt"
check "modes --csv -: the CSV alone on stdout" bash -c \
	"'$maglev' modes default --set guideway.continuous=2 --set guideway.modes=2 --csv - | grep -c '^csv: ' | grep -qx 0"
check "modes: girders alike listed once" grep -q "^girders 1-6 (spans 1-2 of each, 50 m" "$tmp/modes.txt"
check "modes: f1 = 6.481 Hz, antisymmetric" grep -qE "^ +1 +6\.4806.* girder 1, mode 1, antisymmetric" "$tmp/modes.txt"
check "modes: f2 = 10.124 Hz, symmetric" grep -qE "^ +2 +10\.124 .* girder 1, mode 2, symmetric" "$tmp/modes.txt"
check "modes: damping ratio c/(2 m omega) of mode 1 = 0.0503" grep -qE "^ +1 +6\.4806[0-9]* +0\.0503" "$tmp/modes.txt"
check "modes: magnet-passing speed f1 d = 83.3 km/h" grep -qE "magnet spacing d +3\.571 +1 +6\.4806 +83\.3" "$tmp/modes.txt"
check "modes: CSV header" test "$(head -1 "$tmp/modes.csv")" = "girder,mode,f_n [Hz],x [m],phi [1/sqrt(kg)],shape [1]"
check "modes: CSV rows, 6 girders x 4 modes x 81 points" test "$(($(wc -l <"$tmp/modes.csv") - 1))" -eq 1944
check "modes: shapes are 0 at the rigid supports" awk -F, 'NR > 1 && ($4 == "0.000000" || $4 == "25.000000" || $4 == "50.000000") && ($6 > 1e-9 || $6 < -1e-9) { bad = 1 } END { exit bad }' "$tmp/modes.csv"
# modes: rotational restraint and the damping ratio (M-6.5b, M-2.3; test_supports derives them)
"$maglev" modes default --set guideway.spans=1 --set guideway.support_rotation=rigid \
	--set guideway.damping_model=ratio --set guideway.damping_ratio=2% >"$tmp/clamped.txt" 2>"$tmp/err"
check "modes: clamped-clamped span listed so" grep -q "supports rigid clamped x2" "$tmp/clamped.txt"
check "modes: clamped-clamped f1 = (4.7300/pi)^2 6.4806 = 14.6908 Hz, zeta 2 %" grep -qE "^ +1 +14\.6908 +0\.0200 .*symmetric" "$tmp/clamped.txt"
"$maglev" modes default --set guideway.spans=1 --set guideway.support_rotation=rigid,0 >"$tmp/propped.txt" 2>"$tmp/err"
check "modes: propped cantilever f1 = (3.9266/pi)^2 6.4806 = 10.124 Hz" grep -qE "^ +1 +10\.124 " "$tmp/propped.txt"
check "modes: propped cantilever's supports" grep -q "supports rigid clamped, rigid)" "$tmp/propped.txt"
# run's guideway line says the restraint and the damping ratio
"$maglev" run default --set guideway.spans=2 --set guideway.support_rotation=rigid \
	--set guideway.damping_model=ratio --set guideway.damping_ratio=2% >"$tmp/run_clamped.txt" 2>"$tmp/err"
check "run: a clamped guideway's line says clamped, zeta 2 % and f1 14.69 Hz" \
	grep -qE "^guideway   2 spans x 25 m, clamped, EI .*, zeta 2 %, f1 14\.69 Hz" "$tmp/run_clamped.txt"
"$maglev" run default --set guideway.spans=2 --set guideway.support_rotation=5000MN*m/rad >"$tmp/run_kr.txt" 2>"$tmp/err"
check "run: one restraint for all supports, in its shown unit" \
	grep -qE "^guideway   2 spans x 25 m, restrained 5000 MN\*m/rad, EI .*, c 15\.4 kN\*s/m\^2" "$tmp/run_kr.txt"
"$maglev" run default --set guideway.spans=2 >"$tmp/run_pinned.txt" 2>"$tmp/err"
check "run: pinned supports say nothing of rotation" eval "! grep -qE 'clamped|restrained' '$tmp/run_pinned.txt'"
"$maglev" modes default --set guideway.support_rotation=1,2 >"$tmp/err" 2>&1
check "modes: a rotation list of the wrong length refused" grep -q "guideway.support_rotation: needs one value for every support or N+1 = 13 values (got 2)" "$tmp/err"
"$maglev" modes default --set guideway.modes=0 >"$tmp/rigid.txt"
check "modes of a rigid guideway: said so" grep -q "a rigid guideway has no modes" "$tmp/rigid.txt"

# run: a train's summary and JSON
"$maglev" run default --set train.cars=3 --set train.coupler_stiffness=1e6 --json "$tmp/run.json" \
	>"$tmp/run.txt" 2>"$tmp/err"
check "train run: exit 0" test $? -eq 0
check "train run: the worst car named" grep -qE "^  \(car [123], the worst ride of the 3" "$tmp/run.txt"
check "train run: one line per car" test "$(awk '/^  car +a_v/ { on = 1; getline; next } on && /^$/ { on = 0 } on { n++ } END { print n }' "$tmp/run.txt")" -eq 3
check "train run: JSON has 3 cars with peaks and comfort" python3 -c "
import json, sys
d = json.load(open('$tmp/run.json'))
cars = d['cars']
assert len(cars) == 3 and d['train']['cars'] == 3
w = d['train']['worst_car']
assert max(abs(c['peaks']['body_acc']['value']) for c in cars) == abs(cars[w - 1]['peaks']['body_acc']['value'])
assert abs(d['peaks']['body_acc']['value']) == abs(cars[w - 1]['peaks']['body_acc']['value'])
assert all(len(c['comfort']['sperling']) == 3 for c in cars)
"
"$maglev" run default --set train.cars=2 --csv "$tmp/run.csv" -q
check "train CSV: car channels and the coupler" bash -c "head -1 '$tmp/run.csv' | grep -q 'car2_body_acc \[m/s^2\],.*coupler_1 \[N\],gap_1 \[m\]'"
check "train CSV: 16 magnets" bash -c "head -1 '$tmp/run.csv' | grep -q 'gap_16 \[m\]' && ! head -1 '$tmp/run.csv' | grep -q 'gap_17'"
"$maglev" run default --csv "$tmp/one.csv" -q
check "one car's CSV keeps its columns" bash -c "head -1 '$tmp/one.csv' | grep -q '^t \[s\],x_front \[m\],body_heave \[m\],' && ! head -1 '$tmp/one.csv' | grep -q car"

# sweep: worst car and each car's peak
"$maglev" sweep default --speed 300:400:100 --set train.cars=2 --csv "$tmp/sweep.csv" -q
check "train sweep: worst car and each car's columns" bash -c "head -1 '$tmp/sweep.csv' | grep -q 'worst_car,car1_body_acc \[m/s^2\],car1_sperling_mid,car2_body_acc'"
finish
