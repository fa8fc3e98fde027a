#!/usr/bin/env bash
# The gap trap (docs/model.md M-5.3, sec. 9.2): with auto gains a gap sweep retunes the
# controller at every point and changes none of the accelerations, comfort and deck
# results by more than 0.1 %: the sweep says so and why; --hold-gains keeps the base
# scene's gains for every point, and the accelerations then change with the gap.
# usage: test_sweep_gains.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
cp scenes/default.scene "$tmp/s.scene"
gap=(sweep "$tmp/s.scene" --set run.speed=300km/h --over vehicle.gap=10:20:5mm)
why="vehicle.gap: auto gains retune with it; --hold-gains keeps the base scene's"

# the largest relative change (max - min) / max |.| over the runs of the watched columns
# (accelerations, W_k, W_z, deck), computed here from the CSV; COLUMN: of one column only
change() { # FILE [COLUMN]
	awk -F, -v only="${2:-}" '
	NR == 1 { for (i = 1; i <= NF; i++) { n = $i; sub(/ \[.*/, "", n); b = n
		sub(/^car[0-9]+_/, "", b)
		if ((only == "" && (b ~ /^(body|frame|sprung|point|departure_deck)_acc$/ ||
		     b ~ /^deck_acc(_[0-9]+)?$/ || b ~ /^(wk|sperling)_(mid|front|rear)$/)) ||
		    n == only) want[i] = 1 } next }
	/^#/ { next }
	{ for (i in want) { if (!(i in lo) || $i < lo[i]) lo[i] = $i
		if (!(i in hi) || $i > hi[i]) hi[i] = $i } }
	END { m = 0; for (i in want) { a = lo[i] < 0 ? -lo[i] : lo[i]; b = hi[i] < 0 ? -hi[i] : hi[i]
		big = a > b ? a : b; if (big > 0 && (hi[i] - lo[i]) / big > m) m = (hi[i] - lo[i]) / big }
		printf "%.6g\n", m }' "$1"
}
lt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < b) }'; }

# ---- auto gains: the note ----
check "gap sweep, auto gains: exit 0" exit_code 0 "$maglev" "${gap[@]}" --csv "$tmp/auto.csv"
check_showing "it says which key and why on stderr" "$tmp/err" \
	grep -qF "maglev sweep: note: vehicle.gap changes none of the accelerations, comfort and deck results by more than 0.1 %" "$tmp/err"
check_showing "... naming the auto gains and --hold-gains" "$tmp/err" said "$why"
check_showing "and in a '# note:' line of the CSV" "$tmp/auto.csv" \
	grep -qF "# note: vehicle.gap changes none of" "$tmp/auto.csv"
check_showing "... after the end line" "$tmp/auto.csv" \
	awk -v w="$why" '/^# maglev sweep end rows=3$/ { e = 1 } e && index($0, w) { f = 1 }
		END { exit !f }' "$tmp/auto.csv"
auto=$(change "$tmp/auto.csv")
auto_av=$(change "$tmp/auto.csv" body_acc)
check "its watched results are within 0.1 % of each other (largest $auto)" lt "$auto" 1e-3
echo "auto gains: a_v at 10/15/20 mm: $(grep '^[0-9]' "$tmp/auto.csv" | cut -d, -f8 | paste -sd' ')" \
	"(change $auto_av)"

# two keys: the note is per key, along each line of the other (the largest change)
check "speed x gap: exit 0" exit_code 0 "$maglev" sweep "$tmp/s.scene" --speed 300:350:50 \
	--over vehicle.gap=10:20:5mm --csv "$tmp/two.csv"
check_showing "... a note for the gap" "$tmp/err" said "$why"
check_showing "... none for the speed" "$tmp/err" bash -c "! grep -q 'note: run.speed' '$tmp/err'"
check "... one '# note:' line" test "$(grep -c '^# note:' "$tmp/two.csv")" -eq 1

# ---- --hold-gains ----
check "gap sweep, --hold-gains: exit 0" exit_code 0 "$maglev" "${gap[@]}" --hold-gains \
	--csv "$tmp/held.csv"
check_showing "no note" "$tmp/err" bash -c "! grep -q 'note' '$tmp/err'"
check "no '# note:' line" bash -c "! grep -q '^# note' '$tmp/held.csv'"
held_av=$(change "$tmp/held.csv" body_acc)
held_ab=$(change "$tmp/held.csv" frame_acc)
echo "held gains: a_v at 10/15/20 mm: $(grep '^[0-9]' "$tmp/held.csv" | cut -d, -f8 | paste -sd' ')" \
	"(change $held_av; a_b $held_ab)"
# the gains held, with the inductance L = 2 W h0^2/(K i0^2) ... of the 15 mm scene, are not
# those of 10 or 20 mm: the flux loop's bandwidth Kp/L moves by (15/10)^2 and (15/20)^2
check "the car body acceleration changes by more than 1 % ($held_av)" lt 0.01 "$held_av"
check "the frame acceleration by more than 1 % ($held_ab)" lt 0.01 "$held_ab"
# the base point (15 mm) is the base scene: the same run whether its gains are auto or held
check "the 15 mm row is the auto sweep's (but the check)" \
	cmp <(sed -n 4p "$tmp/auto.csv" | sed 's/,[^,]*$//') <(sed -n 4p "$tmp/held.csv" | sed 's/,[^,]*$//')
# M-5.3 for the default scene (docs/model.md): a_p 50.26 1/m, a_d 1.600 s/m, Kp 16.31 V m/A,
# Ki 5.655 V m/(A s)
check_showing "a '# hold-gains:' line gives the base scene's gains of M-5.3" "$tmp/held.csv" \
	awk '/^# hold-gains:/ { for (i = 1; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
		ok = v["controller.kp"] > 16.305 && v["controller.kp"] < 16.315 &&
		     v["controller.ki"] > 5.6545 && v["controller.ki"] < 5.6555 &&
		     v["controller.gap_gain"] > 50.255 && v["controller.gap_gain"] < 50.265 &&
		     v["controller.rate_gain"] > 1.5995 && v["controller.rate_gain"] < 1.6005; found = 1 }
		END { exit !(found && ok) }' "$tmp/held.csv"

# ---- keys that do not retune ----
check "speed sweep: exit 0" exit_code 0 "$maglev" sweep "$tmp/s.scene" --speed 200:400:100 \
	--csv "$tmp/speed.csv"
check "a speed sweep has no note of a key that changes nothing" bash -c "! grep -q 'note: .*changes none' '$tmp/err' '$tmp/speed.csv'"
check "heave_freq held: exit 0" exit_code 0 "$maglev" sweep "$tmp/s.scene" --set \
	run.speed=300km/h --over controller.heave_freq=5:7:1 --hold-gains --csv "$tmp/hf.csv"
check_showing "a key of the auto rule, its gains held: the note says they are held" "$tmp/err" \
	said "controller.heave_freq: the auto gains it tunes are held (--hold-gains)"
check "heave_freq, auto: exit 0" exit_code 0 "$maglev" sweep "$tmp/s.scene" --set \
	run.speed=300km/h --over controller.heave_freq=5:7:1 --csv "$tmp/hfa.csv"
check "... it retunes them and changes the results: no note" bash -c "! grep -q note '$tmp/err'"
check_showing "explicit gains: --hold-gains says there is nothing to hold" "$tmp/err" \
	refused_by 0 "not auto" "$maglev" "${gap[@]}" --hold-gains --set controller.kp=16 \
	--set controller.ki=5 --set controller.gap_gain=50 --set controller.rate_gain=1.6

# ---- --resume does not mix a held sweep with an auto one ----
for pair in "auto.csv --hold-gains" "held.csv "; do
	set -- $pair
	cp "$tmp/$1" "$tmp/mix.csv"
	check_refused "--resume of $1 ${2:-without --hold-gains}" 2 \
		"another scene, overrides or --hold-gains" "$maglev" "${gap[@]}" ${2:-} \
		--csv "$tmp/mix.csv" --resume
	check "... leaves it whole" cmp "$tmp/$1" "$tmp/mix.csv"
done
cp "$tmp/held.csv" "$tmp/again.csv"
check "--resume of a held sweep with --hold-gains: exit 0, the same bytes" \
	bash -c "'$maglev' ${gap[*]} --hold-gains --csv '$tmp/again.csv' --resume 2>/dev/null && cmp '$tmp/held.csv' '$tmp/again.csv'"
# shards: no note (a shard has part of the grid); merge carries the '# hold-gains:' line
for k in 1 2; do
	"$maglev" "${gap[@]}" --hold-gains --shard $k/2 --csv "$tmp/sh$k.csv" --quiet
done
check "a held sweep's shards merge into the one-machine file, '# hold-gains:' line and all" \
	bash -c "'$maglev' merge '$tmp/merged.csv' '$tmp/sh1.csv' '$tmp/sh2.csv' && cmp '$tmp/merged.csv' '$tmp/held.csv'"
finish
