#!/usr/bin/env bash
# maglev bode as a user types it: the margins printed are the ones the core
# computes (test_bode checks those against the poles and tune), the CSV and
# its columns, the refusals.  usage: test_bode_cli.sh MAGLEV (from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
check "bode default: exit 0" exit_code 0 "$maglev" bode default
cp "$tmp/out" "$tmp/default.txt"
check "names where the loop is broken" grep -q "broken at the outer loop's flux reference" "$tmp/default.txt"
check "names the girder and its modes" grep -q "on girder 6 (1 span) with its 20 modes" "$tmp/default.txt"
check "prints the phase margin" grep -Eq "phase margin +97\.[0-9]+ deg at 5\.[0-9]+ Hz" "$tmp/default.txt"
check "says the closed loop is stable" grep -q "closed loop   stable at the nominal gains" "$tmp/default.txt"
# in tune's configuration (a_d = 0, a_p = 10 1/m) every loop's margin x 10 is tune's K_cr
"$maglev" tune default --method poles >"$tmp/tune.txt"
kcr=$(sed -n 's/.*K_cr = \([0-9.]*\) 1\/m.*/\1/p' "$tmp/tune.txt" | head -1)
"$maglev" bode default --set controller.gap_gain=10 --set controller.rate_gain=0 --rigid >"$tmp/ad0.txt"
gm=$(sed -n '/every magnet/,$p' "$tmp/ad0.txt" | sed -n 's/.*gain margin   x\([0-9.]*\) .*/\1/p')
check "every loop's gain margin x a_p = tune's K_cr ($gm x 10 against $kcr, 4 digits)" \
	awk -v g="$gm" -v k="$kcr" 'BEGIN { exit !(g * 10 / k > 0.9995 && g * 10 / k < 1.0005) }'
check "a loop with a finite margin says where it oscillates" \
	grep -Eq "gain margin   x6\.51[0-9]* \(\+16\.2[0-9] dB\) at 5\.20[0-9]* Hz" "$tmp/ad0.txt"
check "--csv: exit 0" exit_code 0 "$maglev" bode default --magnet 8 --csv "$tmp/b.csv" --points 50
check "--csv: says what it wrote" bash -c \
	"'$maglev' bode default --magnet 8 --csv '$tmp/b.csv' --points 50 | grep -qx 'csv: $tmp/b.csv (50 frequencies: f, gain, phase, re and im of L)'"
check "--csv -: the CSV alone on stdout, no csv: line in it" bash -c \
	"'$maglev' bode default --csv - --points 5 | grep -c '^csv: ' | grep -qx 0"
check "--csv: the header" test "$(head -1 "$tmp/b.csv")" = "f [Hz],log10_f [1],magnitude [1],gain_db [dB],phase [deg],re [1],im [1]"
check "--csv: 50 rows from 0.01 to 1000 Hz" \
	bash -c "[ \$(wc -l <'$tmp/b.csv') -eq 51 ] && sed -n 2p '$tmp/b.csv' | grep -q '^0.01,' && tail -1 '$tmp/b.csv' | grep -q '^1000,'"
check "--csv: gain_db = 20 log10 magnitude, magnitude = |re + j im|" \
	awk -F, 'NR > 1 { m = sqrt($6 * $6 + $7 * $7); if (($3 - m) ^ 2 > 1e-12 * m * m || ($4 - 20 * log($3) / log(10)) ^ 2 > 1e-8) bad = 1 } END { exit bad }' "$tmp/b.csv"
refuse() { # DESCRIPTION MESSAGE ARGS...
	local what=$1 msg=$2
	shift 2
	check_refused "$what" 2 "$msg" "$maglev" bode default "$@"
}
refuse "--magnet 9 of 8" "the car has 8 magnets" --magnet 9
refuse "--magnet 0" "a magnet number 1..K" --magnet 0
refuse "--car 2 of one car" "the train has 1 car" --car 2
refuse "--car 0" "a car number 1..C" --car 0
refuse "--car 4 of 3" "the train has 3 cars" --set train.cars=3 --car 4
refuse "--from 0" "from 0.0001 to below 100000" --from 0
refuse "--to below --from" "above --from" --from 10 --to 5
# the range bode answers: 1e-4 Hz to 1e5 Hz (1e-300 to 1e300 once gave 48 of 50 rows inf,inf,nan)
refuse "--from 1e-300 --to 1e300" "from 0.0001 to below 100000, the range bode answers (got 1e-300)" \
	--from 1e-300 --to 1e300 --points 50 --csv "$tmp/huge.csv"
check "--from 1e-300: no file written" test ! -e "$tmp/huge.csv"
refuse "--to 1e6" "at most 100000, the highest bode answers (got 1e6)" --to 1e6
refuse "--from 9e-5" "from 0.0001" --from 9e-5
check "--from 1e-4 --to 1e5 (the bounds): exit 0, every row finite, both ends there" bash -c \
	"'$maglev' bode default --from 1e-4 --to 1e5 --points 19 --csv '$tmp/edge.csv' >/dev/null && \
	[ \$(wc -l <'$tmp/edge.csv') -eq 20 ] && ! grep -qi 'inf\|nan' '$tmp/edge.csv' && \
	sed -n 2p '$tmp/edge.csv' | grep -q '^0.0001,' && tail -1 '$tmp/edge.csv' | grep -q '^100000,'"
check "help bode states the range" bash -c "'$maglev' help bode | tr -s ' \n' ' ' | grep -q '1e-4 Hz at least' && \
	'$maglev' help bode | tr -s ' \n' ' ' | grep -q '1e5 Hz at most'"
# --magnet K picks magnet K of car --car C: any magnet of the train, said in the help
check "help bode: --magnet is of car --car C, any magnet of the train" bash -c \
	"'$maglev' help bode | tr -s ' \n' ' ' | grep -q 'of car C (--car): any magnet of the train is --car C --magnet K'"
check "--car 2 --magnet 5 of a 3-car train: that loop is broken" bash -c \
	"'$maglev' bode default --set train.cars=3 --car 2 --magnet 5 --rigid | grep -q 'open loop L(s) of magnet 5 of 8 of car 2 of 3'"
refuse "--points 1" "2 to 100000" --points 1
# a train: the whole train in the plant, the loop of the car asked for
train=(--set train.cars=3 --set 'train.coupler_stiffness=500 kN/m' --set 'train.coupler_damping=20 kN*s/m')
check "bode of a train, --car 3: exit 0" exit_code 0 "$maglev" bode default "${train[@]}" --car 3 --rigid
cp "$tmp/out" "$tmp/train.txt"
check "names the car whose magnet's loop is broken" grep -q "open loop L(s) of magnet 1 of 8 of car 3 of 3, broken .* the train's other 23 closed" "$tmp/train.txt"
check "says the whole train is the plant" grep -q "the whole train of 3 cars and its couplers (k_c = 500 kN/m, c_c = 20 kN\*s/m), car 3's middle" "$tmp/train.txt"
check "every loop: all the train's magnets" grep -q "of all 24 magnets of the 3 cars raised or lowered at once" "$tmp/train.txt"
# the train is its own mirror image: car 3's front magnet is car 1's rear one, the middle car is not
margins() { sed -n '/open loop/,/^$/p' "$1" | tail -n +2; }
"$maglev" bode default "${train[@]}" --car 1 --magnet 8 --rigid >"$tmp/train18.txt"
"$maglev" bode default "${train[@]}" --car 2 --rigid >"$tmp/train2.txt"
check "car 3's magnet 1 has car 1's magnet 8's margins (mirror image)" cmp -s <(margins "$tmp/train.txt") <(margins "$tmp/train18.txt")
check "car 2's magnet 1 has others (two couplers)" bash -c "! cmp -s <(sed -n '/open loop/,/^\$/p' '$tmp/train.txt' | tail -n +2) <(sed -n '/open loop/,/^\$/p' '$tmp/train2.txt' | tail -n +2)"
check "tune of a train: says whose gains it raises" bash -c "'$maglev' tune default ${train[*]@Q} --method poles | grep -q 'The gain of every magnet of every car'"
finish
