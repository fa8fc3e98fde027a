#!/usr/bin/env bash
# The explorer as a first-time user meets it at 80x24 (issue 26): the sweep
# prompt's text replaced by the first key, no line cut at the right edge
# mid-word without a marker (message line, view headers), the sweep view coded
# as maglev plot codes reference families, a train shown on its worst car, the
# span channels not called a car's, the loop view saying it computes, the help
# paged by PgDn.  Each case drives `maglev tui` by a key script on a copy of
# the default scene and asserts lines of the dumped text.
# usage: test_tui_edges.sh MAGLEV   (run from the project root)
set -u
maglev=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
export LC_ALL=C.UTF-8
unset NO_COLOR
mkdir "$tmp/scenes"
cp scenes/default.scene "$tmp/scenes/"
hasre() { grep -Eq -- "$2" "$1"; }

tui() { # NAME [ARGS...] < script: the final screen in $tmp/NAME.txt
	local name=$1
	shift
	cat >"$tmp/$name.keys"
	(cd "$tmp" && "$maglev" tui scenes/default.scene "$@" --script "$name.keys" \
		--dump "$name.txt" >"$name.out" 2>"$name.err")
	local rc=$?
	if [ $rc -ne 0 ]; then bad "$name: exit status $rc" "$tmp/$name.err"; fi
}

# A line cut at the right edge: as wide as the screen (80) and ending in two letters (a
# word's middle: "the girder'", "(p: channe", "scaled to"), or in '(' or ','.  Looked for
# on the view's first two lines (its header, wrapped) and the message line's two; a line
# cut on purpose ends with "…".  Whole words that end at the edge: the modes view's
# "closed-loop poles", the locus's "N Hz".
cut_lines() { # FILE: prints the cut lines; status 0 when there is none
	awk '(NR == 3 || NR == 4 || NR == 22 || NR == 23) && length($0) >= 80 &&
		$0 ~ /([A-Za-z][A-Za-z'"'"']|[(,]|to)$/ && $0 !~ / (poles|Hz)$/ \
		{ print NR ": " $0; bad = 1 } END { exit bad }' "$1"
}
no_cut() { # NAME: a check that the dump of NAME has no cut line
	check_showing "$1 80x24: no line cut mid-word at the right edge without a marker" \
		"$tmp/$1.txt" cut_lines "$tmp/$1.txt"
}

# --- 1. the sweep prompt: the first key replaces the offered range
tui sweep_heat <<'EOF'
wait
key w
type run.speed=200:500:50 vehicle.gap=10:20:5
key Enter
wait
EOF
check_showing "w, two ranges typed over the offered one: a heat map of v and gap, no error" \
	"$tmp/sweep_heat.txt" bash -c "grep -Eq 'by v(, up| and, up,) gap \[mm\]' '$tmp/sweep_heat.txt' &&
		! grep -q 'sweep: ' '$tmp/sweep_heat.txt'"
check_showing "the heat map: 7 x 3 runs of the ranges typed" "$tmp/sweep_heat.txt" \
	hasre "$tmp/sweep_heat.txt" 'v x gap \(7 x 3\): 21/21 runs'
no_cut sweep_heat

tui sweep_bad <<'EOF'
wait
key w
type run.speed=200:500
key Enter
EOF
check_showing "a range without its step: the error says what it got first" "$tmp/sweep_bad.txt" \
	hasre "$tmp/sweep_bad.txt" "^sweep: got 'run.speed=200:500', wanted KEY=FROM:TO:STEP"
check_showing "the error's end on the message line's second row, not cut" "$tmp/sweep_bad.txt" \
	hasre "$tmp/sweep_bad.txt" 'and a second for a heat map$'
no_cut sweep_bad

# --- 2. every view's header and the message line at 80x24, on the default scene and on a
# train of 3 cars over girders of 3 spans
for v in 1 2 3 4 5 6; do
	tui "view$v" <<EOF
wait
key $v
wait
EOF
	no_cut "view$v"
done
for v in 1 2 4 5 6; do # the sweep (3) of a train on continuous girders: a minute of runs
	tui "train_view$v" --set train.cars=3 --set guideway.continuous=3 <<EOF
wait
key $v
wait
EOF
	no_cut "train_view$v"
done
check_showing "train, loop view (5): its title wrapped over two lines, whole" "$tmp/train_view5.txt" \
	bash -c "sed -n 3,4p '$tmp/train_view5.txt' | tr '\n' ' ' |
		grep -q \"car 1 of 3: magnet 1's loop, broken at the flux reference (a_p a_d); the girder's lowest modes (g)\""
check_showing "modes view (6) of girder 6: its title whole" "$tmp/view6.txt" \
	hasre "$tmp/view6.txt" '^girder 6 \(span 6\) modes, scaled to 1 '
check_showing "sweep view (3): the legend's heading whole" "$tmp/view3.txt" \
	hasre "$tmp/view3.txt" 'reference speeds \[km/h\], i = 1, 2, \.\.\.:$'
tui edit_speed <<'EOF'
wait
key /
type run.speed
key Enter
key Enter
EOF
check_showing "the value editor's message whole on one line (the editor's row free)" \
	"$tmp/edit_speed.txt" hasre "$tmp/edit_speed.txt" \
	'^a value with its unit \(e\.g\. km/h\): Enter sets it, Esc keeps the old one$'
no_cut edit_speed
tui help_continuous <<'EOF'
wait
key /
type guideway.continuous
key Enter
EOF
check_showing "a long parameter help wraps over two lines" "$tmp/help_continuous.txt" \
	bash -c "sed -n 22p '$tmp/help_continuous.txt' | grep -q '^guideway.continuous: spans per girder' &&
		sed -n 23p '$tmp/help_continuous.txt' | grep -q '^girder takes the rest of N'"
no_cut help_continuous

# --- 7. the parameter help says the unit shown (a bare number is km/h)
tui help_speed <<'EOF'
wait
key /
type run.speed
key Enter
EOF
check_showing "run.speed's help: shown and typed in km/h, SI unit m/s" "$tmp/help_speed.txt" \
	hasre "$tmp/help_speed.txt" '^run.speed: vehicle speed v \(shown and typed in km/h; SI unit m/s\)$'

# --- 4. the sweep view's reference families coded as maglev plot codes them
check_showing "sweep view (3): the legend's lines coded S, D, FH, FP as maglev plot's" \
	"$tmp/view3.txt" bash -c "grep -q '│S span f1 6.48 Hz' '$tmp/view3.txt' &&
		grep -q '│D magnets f3 58.3 Hz' '$tmp/view3.txt' &&
		grep -q '│FH frame heave 4.96 Hz' '$tmp/view3.txt' &&
		grep -q '│FP frame pitch 5.19 Hz' '$tmp/view3.txt'"
check_showing "sweep view (3): no family lettered A B C D (the order of appearance)" \
	"$tmp/view3.txt" bash -c "! grep -Eq '│[ABC] (span|magnets|frame)' '$tmp/view3.txt'"
check_showing "sweep view (3): the strips' codes on top (FP whole, D, S)" "$tmp/view3.txt" \
	hasre "$tmp/view3.txt" '│ +1\.23 .*D S +D +\*FP '
check_showing "sweep view (3): the no-peak line names the families by code" "$tmp/view3.txt" \
	hasre "$tmp/view3.txt" 'S 583 \(layout leaves 12 %\), D 750, FH 447'

# --- 5. a train: its worst car shown at the run's end, the deck's acceleration not a car's
tui train_end --set train.cars=3 --set guideway.continuous=3 <<'EOF'
wait
EOF
check_showing "3 cars on girders of 3 spans: car 2 shown, as maglev run's worst" "$tmp/train_end.txt" \
	bash -c "grep -q 'a_v \[m/s^2\] car 2 ' '$tmp/train_end.txt' &&
		grep -q '^showing car 2, the worst ride of the 3' '$tmp/train_end.txt'"
worst=$(cd "$tmp" && "$maglev" run scenes/default.scene --set train.cars=3 --set guideway.continuous=3 2>&1 |
	sed -n 's/.*(car \([0-9]*\), the worst ride of the 3.*/\1/p')
check "maglev run on the same scene says car 2 is the worst (got '$worst')" test "$worst" = 2
check_showing "a_deck's strip: no car named, its peak's instant and span kept" "$tmp/train_end.txt" \
	hasre "$tmp/train_end.txt" '│a_deck \[m/s\^2\] peak -?[0-9.]+ at [0-9.]+ s span [0-9]+$'
tui train_pick --set train.cars=3 --set guideway.continuous=3 <<'EOF'
wait
key ]
key 1
wait
EOF
check_showing "] after the end: car 3 (from the worst, 2), kept" "$tmp/train_pick.txt" \
	hasre "$tmp/train_pick.txt" 'a_v \[m/s\^2\] car 3 '

# --- 6. the loop view says it computes while its job runs
tui loop_busy --set train.cars=3 --set guideway.continuous=3 <<EOF
key 5
dump $tmp/loop_busy_mid.txt
wait
EOF
check_showing "loop view (5) of a train on continuous girders: 'computing the loop' while it runs" \
	"$tmp/loop_busy_mid.txt" hasre "$tmp/loop_busy_mid.txt" \
	'^computing the loop \.\.\. \(3 cars, 6 modes a girder\)'
check_showing "loop view (5): 0 dB and -180 deg labelled on their lines" "$tmp/view5.txt" \
	bash -c "grep -Eq '^      0 ⠤' '$tmp/view5.txt' && grep -Eq '^   -180 ·' '$tmp/view5.txt'"
check_showing "loop view (5): the locus's top label a frequency in Hz" "$tmp/view5.txt" \
	hasre "$tmp/view5.txt" 'Im 1/s.* [0-9.]+ Hz$'
im_over_re() { grep -B1 'Re 1/s' "$1" | head -1 | cut -c46- | grep -Eq -- '-[0-9]'; }
check_showing "loop view (5): no Im tick on the plot's last row, over the Re axis's" \
	"$tmp/train_view5.txt" bash -c "$(declare -f im_over_re); ! im_over_re '$tmp/train_view5.txt'"

# --- 3. the elevation's default motion scale: the gap over the frame-deck dots
check_showing "elevation (4): 5 mm a dot of the motion (h0 = 15 mm over 4 dots)" "$tmp/view4.txt" \
	hasre "$tmp/view4.txt" '^1 dot: settled line [0-9.]+ mm, motion about it 5 mm'
check_showing "elevation (4): a line names body, frame, magnets, deck, piers" "$tmp/view4.txt" \
	hasre "$tmp/view4.txt" '^car: body \(box\) over frame \(line\) over magnets'

# --- 7. the help pages with PgDn; the plots' right column not a marker at the run's end
tui help_pgdn <<'EOF'
wait
key ?
key PgDn
EOF
check_showing "? then PgDn: a page down (lines above said), not 'no such key here'" \
	"$tmp/help_pgdn.txt" bash -c "grep -q -- '-- [0-9]* lines above: k, Up, PgUp --' '$tmp/help_pgdn.txt' &&
		! grep -q 'no such key' '$tmp/help_pgdn.txt'"
check_showing "run view (1) at the run's end: no marker line down the plots' right column" \
	"$tmp/view1.txt" bash -c "! sed -n 5,9p '$tmp/view1.txt' | grep -q '│\$'"
finish
