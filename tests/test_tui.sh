#!/usr/bin/env bash
# The terminal explorer as a user meets it, read from its screen: each case
# drives `maglev tui` by a key script on a headless 80x24 (or other) screen
# and asserts lines of the dumped text.
# usage: test_tui.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
export LC_ALL=C.UTF-8
unset NO_COLOR
has() { grep -Fq -- "$2" "$1"; }      # dump contains the text
hasre() { grep -Eq -- "$2" "$1"; }    # dump matches the extended regex
line_of() { grep -F -- "$2" "$1" | head -1; }

# tui NAME [ARGS...] < script: runs the script, the final screen in $tmp/NAME.txt
tui() {
	local name=$1
	shift
	cat >"$tmp/$name.keys"
	"$maglev" tui "$@" --script "$tmp/$name.keys" --dump "$tmp/$name.txt" 2>"$tmp/$name.err"
	local rc=$?
	if [ $rc -ne 0 ]; then bad "$name: exit status $rc" "$tmp/$name.err"; fi
}

# --- opening: the default scene, the frame, the stability line, a finished run
tui open scenes/default.scene <<'EOF'
wait
EOF
check_showing "80x24: 24 lines" "$tmp/open.txt" test "$(wc -l <"$tmp/open.txt")" -eq 24
check_showing "80x24: no line wider than 80" "$tmp/open.txt" \
	test "$(wc -L <"$tmp/open.txt")" -le 80
check_showing "title names the scene and the views" "$tmp/open.txt" \
	hasre "$tmp/open.txt" '^ maglev scenes/default.scene .*1 run +2 peaks +3 sweep +4 elev +5 loop +6 modes +\? help'
check_showing "stability line: stable, slowest pole" "$tmp/open.txt" \
	hasre "$tmp/open.txt" '^stable: slowest pole \(flux/integrator\) -0\.3467 1/s, time constant 2\.88 s'
check_showing "parameter rows grouped by section, value with unit" "$tmp/open.txt" \
	hasre "$tmp/open.txt" '^\[guideway\]'
check_showing "span length shown with its unit" "$tmp/open.txt" hasre "$tmp/open.txt" '^>?.span_length +25 m '
check_showing "the run completed" "$tmp/open.txt" hasre "$tmp/open.txt" '^run 1 completed: 2925 steps'
check_showing "car body acceleration peak with its instant" "$tmp/open.txt" \
	has "$tmp/open.txt" "peak 0.4904 at 1.843 s"
check_showing "braille plot in a UTF-8 locale" "$tmp/open.txt" grep -q $'\xe2\xa3' "$tmp/open.txt"

# --- an edit with units is accepted, shown, and changes the shown peak
tui edit scenes/default.scene <<'EOF'
key /
type vehicle.gap
key Enter Enter
type 30 mm
key Enter
wait
EOF
check_showing "edit: the row shows the new value" "$tmp/edit.txt" hasre "$tmp/edit.txt" '^>gap +30 mm '
check_showing "edit: accepted, with the old value" "$tmp/edit.txt" \
	has "$tmp/edit.txt" "vehicle.gap = 30 mm (was 15 mm)   u: undo"
check_showing "edit: a new run" "$tmp/edit.txt" hasre "$tmp/edit.txt" '^run 2 completed'
check_showing "edit: the shown minimum gap changed" "$tmp/edit.txt" has "$tmp/edit.txt" "min 24.31 at 2.609 s"
check_showing "edit: the title says modified" "$tmp/edit.txt" has "$tmp/edit.txt" "[modified]"

# --- a bare number typed is in the unit on screen (km/h, mm), not SI
tui bare_speed scenes/default.scene <<'EOF'
key /
type run.speed
key Enter Enter
type 100
key Enter
EOF
check_showing "bare number: 100 for run.speed is 100 km/h (the unit shown)" "$tmp/bare_speed.txt" \
	has "$tmp/bare_speed.txt" "run.speed = 100 km/h (was 400 km/h)"
check_showing "bare number: the row shows 100 km/h" "$tmp/bare_speed.txt" \
	hasre "$tmp/bare_speed.txt" '^>speed +100 km/h '
tui bare_gap scenes/default.scene <<'EOF'
key /
type vehicle.gap
key Enter Enter
type 20
key Enter
EOF
check_showing "bare number: 20 for vehicle.gap is 20 mm, accepted" "$tmp/bare_gap.txt" \
	has "$tmp/bare_gap.txt" "vehicle.gap = 20 mm (was 15 mm)"
tui bare_list scenes/default.scene <<'EOF'
key /
type settlement.supports
key Enter Enter
type 0, 5, 10, 5, 0, 0, 0, 0, 0, 0, 0, 0, 0
key Enter
EOF
check_showing "bare numbers in a list are in the unit shown (mm)" "$tmp/bare_list.txt" \
	has "$tmp/bare_list.txt" "settlement.supports = 0 mm, 5 mm, 10 mm"

# --- an invalid value is refused in place with its reason; the old value stays
tui refuse scenes/default.scene <<'EOF'
key /
type vehicle.gap
key Enter Enter
type -10 mm
key Enter
EOF
check_showing "refused: the reason" "$tmp/refuse.txt" \
	has "$tmp/refuse.txt" "vehicle.gap = -10 mm refused (still 15 mm): must be > 0 mm (got -10 mm)"
check_showing "refused: the row keeps 15 mm" "$tmp/refuse.txt" hasre "$tmp/refuse.txt" '^>gap +15 mm '
check_showing "refused: no new run" "$tmp/refuse.txt" hasre "$tmp/refuse.txt" '^run 1 completed'
tui refuse_unit scenes/default.scene <<'EOF'
key /
type run.speed
key Enter Enter
type 450 kg
key Enter
EOF
check_showing "refused: a unit of the wrong kind" "$tmp/refuse_unit.txt" \
	hasre "$tmp/refuse_unit.txt" '^run\.speed = 450 kg refused \(still 400 km/h\): must be in km/h'

# --- undo and redo
tui undo2 scenes/default.scene <<EOF
key /
type vehicle.gap
key Enter Enter
type 30 mm
key Enter
wait
key u
wait
dump $tmp/undone.txt
key U
wait
EOF
check_showing "undo: the row is 15 mm again" "$tmp/undone.txt" hasre "$tmp/undone.txt" '^>gap +15 mm '
check_showing "undo: says what it undid" "$tmp/undone.txt" has "$tmp/undone.txt" "undone: vehicle.gap = 30 mm (was 15 mm)"
check_showing "undo: the peak of the first run again" "$tmp/undone.txt" has "$tmp/undone.txt" "min 9.308 at 2.609 s"
check_showing "redo: 30 mm again" "$tmp/undo2.txt" hasre "$tmp/undo2.txt" '^>gap +30 mm '

# --- reset to default
tui reset scenes/yau2009-mg2.scene <<'EOF'
key /
type vehicle.gap
key Enter d
wait
EOF
check_showing "d: reset to the default 15 mm" "$tmp/reset.txt" has "$tmp/reset.txt" "vehicle.gap = 15 mm (was 30 mm)"

# --- the stability line follows the gains: the paper's flux-pi law cannot hold the magnet
tui unstable scenes/default.scene <<'EOF'
key /
type controller.law
key Enter Enter
type flux-pi
key Enter
wait
EOF
check_showing "flux-pi: UNSTABLE with the pole and the time to double" "$tmp/unstable.txt" \
	hasre "$tmp/unstable.txt" '^UNSTABLE: frame pitch pole 1\.077\+0i 1/s doubles a disturbance every 0\.644 s'
check_showing "flux-pi: the run ends in contact" "$tmp/unstable.txt" hasre "$tmp/unstable.txt" '^run 2 CONTACT: magnet [0-9]+ at t = '
tui step_law scenes/default.scene <<'EOF'
key / 
type controller.law
key Enter Left
wait
EOF
check_showing "Left on a choice: the previous one" "$tmp/step_law.txt" \
	has "$tmp/step_law.txt" "controller.law = flux-pi (was flux-gap)"

# --- save, then maglev run of the saved file gives the peaks the explorer shows
tui save scenes/default.scene <<EOF
key /
type run.speed
key Enter Enter
type 450 km/h
key Enter
wait
key s C-u
type $tmp/saved.scene
key Enter
wait
dump $tmp/saved_run.txt
key 2
wait
EOF
check_showing "save: says where, and that maglev run reads it" "$tmp/saved_run.txt" \
	has "$tmp/saved_run.txt" "saved $tmp/saved.scene (1 key edited in place): \`maglev run"
check_showing "save: the title names the file, not modified" "$tmp/saved_run.txt" \
	hasre "$tmp/saved_run.txt" "^ maglev $tmp/saved.scene  "
"$maglev" run "$tmp/saved.scene" >"$tmp/saved.out" 2>&1
for peak in "car body acceleration" "frame acceleration" "minimum gap" "largest coil current"; do
	want=$(grep -F "  $peak" "$tmp/saved.out" | head -1 | sed -E 's/.* ([-0-9.e+]+ (m\/s\^2|mm|A)) +([0-9.]+) +([0-9.]+) .*/\1 \3 \4/')
	got=$(grep -F "$peak" "$tmp/save.txt" | head -1 |
		sed -E 's/.* ([-0-9.e+]+ (m\/s\^2|mm|A)) +([0-9.]+) +([0-9.]+).*/\1 \3 \4/')
	check_showing "save: maglev run gives the explorer's $peak ($want)" "$tmp/save.txt" test -n "$want" -a "$want" = "$got"
done
check_showing "peaks view: mid-span peaks by span" "$tmp/save.txt" hasre "$tmp/save.txt" '^8 +[0-9.]+ +[0-9.]+'

# --- open a scene file; a file that does not read leaves the scene as it was
tui open_file scenes/default.scene <<EOF
key o C-u
type $tmp/none.scene
key Enter
dump $tmp/open_bad.txt
key o C-u
type scenes/yau2009-mg2.scene
key Enter
key /
type vehicle.gap
key Enter
wait
EOF
check_showing "open: a missing file is reported, the scene kept" "$tmp/open_bad.txt" \
	bash -c "grep -Fq 'none.scene: cannot open' '$tmp/open_bad.txt' && grep -Eq '^ maglev scenes/default.scene ' '$tmp/open_bad.txt'"
check_showing "open: the title names the opened file" "$tmp/open_file.txt" hasre "$tmp/open_file.txt" '^ maglev scenes/yau2009-mg2.scene  '
check_showing "open: its values" "$tmp/open_file.txt" hasre "$tmp/open_file.txt" '^>gap +30 mm '
check_showing "open: its stability (the paper's flux-pi)" "$tmp/open_file.txt" hasre "$tmp/open_file.txt" '^UNSTABLE: '

# --- tune: Z-N from the poles, offered, applied
tui tune scenes/default.scene <<EOF
key t
wait
dump $tmp/tune_dialog.txt
key a
wait
EOF
check_showing "tune: the dialog gives K_cr and T_cr from the poles" "$tmp/tune_dialog.txt" \
	has "$tmp/tune_dialog.txt" "K_cr = 30.92 1/m, T_cr = 0.1927 s"
check_showing "tune: and by simulation" "$tmp/tune_dialog.txt" has "$tmp/tune_dialog.txt" "K_cr = 30.57 1/m"
check_showing "tune: a applies the gains from the poles" "$tmp/tune.txt" \
	has "$tmp/tune.txt" "tune from poles: controller.gap_gain = 18.5491 1/m"

# --- run.approach: the position axis and the route strip begin at -approach
tui approach scenes/default.scene --set run.approach=200 <<'EOF'
wait
key a
EOF
check_showing "approach: the run takes a/v longer" "$tmp/approach.txt" hasre "$tmp/approach.txt" '^run 1 completed: 4725 steps'
check_showing "approach: the position axis runs from -200 m to 325 m" "$tmp/approach.txt" \
	hasre "$tmp/approach.txt" 'x \[m\] +-200 .*0.*325 *$'

# --- compare: pin a run, overlay the next, difference in peaks
tui compare scenes/default.scene <<'EOF'
wait
key c
key /
type settlement.profile
key Enter Enter
type none
key Enter
wait
key 2
EOF
check_showing "compare: the pinned run is named" "$tmp/compare.txt" has "$tmp/compare.txt" "pinned run 1: completed"
check_showing "compare: a difference column" "$tmp/compare.txt" hasre "$tmp/compare.txt" '^peak .*pinned +diff$'
check_showing "compare: body acceleration against the pinned 0.4904" "$tmp/compare.txt" \
	hasre "$tmp/compare.txt" '^car body acceleration .* 0\.4904 m/s\^2 +[-+][0-9.]+ %'

# --- sweep view: peaks against speed with the reference speeds
tui sweep scenes/default.scene <<'EOF'
key w C-u
type 300:500:50
key Enter
wait
EOF
check_showing "sweep: all runs done" "$tmp/sweep.txt" has "$tmp/sweep.txt" "v 300:500:50 km/h: 5/5 runs"
check_showing "sweep: reference speeds listed by family, coded as maglev plot's (FH)" "$tmp/sweep.txt" hasre "$tmp/sweep.txt" "^.*│FH frame heave 4\.96 Hz \(f L/i\): 447"
check_showing "sweep: each reference line coded on top (or * where families meet)" "$tmp/sweep.txt" \
	hasre "$tmp/sweep.txt" '│ +[0-9.]+ +D +FH F'
tui sweepfull scenes/default.scene <<'EOF'
key 3
wait
EOF
check_showing "sweep: the span-passing family is not cut off at 80 columns" "$tmp/sweepfull.txt" \
	hasre "$tmp/sweepfull.txt" "│S span f1 6\.48 Hz \(f L/i\): 583 292 194"
check_showing "sweep: a rise without a peak says where the first orders lie" "$tmp/sweepfull.txt" \
	has "$tmp/sweepfull.txt" "a_v rises to 700 km/h, no peak inside; i = 1:"
# span passing at 583 km/h: the eight magnets 25/7 m apart leave 1/8 of the span's free
# vibration (docs/model.md M-9.2b, checked by RK4 in test_layout), so no peak there
check_showing "sweep: and how much of a span resonance the layout leaves (1/8 at 583 km/h)" \
	"$tmp/sweepfull.txt" has "$tmp/sweepfull.txt" "S 583 (layout leaves 12 %)"

# --- the sweep's answer (docs/model.md M-9.9): the allowed speed and the failing points, the
# same as maglev sweep finds over the same range (370.681 km/h, deck_acc), each mark where
# its speed falls on the strip's columns (the x axis: 100 under its first, 700 over its last)
"$maglev" sweep scenes/default.scene --speed 100:700:10 --csv "$tmp/answer.csv" -q
check_showing "sweep: the allowed speed, as maglev sweep prints it (to 4 digits), and the marks' legend" \
	"$tmp/sweepfull.txt" bash -c "grep -q '^# allowed: run.speed first fails at [0-9.]* m/s (370.681 km/h): deck_acc reaches 100 %' '$tmp/answer.csv' && grep -q '│allowed v 370.7 km/h: deck_acc reaches 100 %' '$tmp/sweepfull.txt' && grep -q '│(│ marks it, ! a failing point)' '$tmp/sweepfull.txt'"
# a range failing at its first speed and passing later (deck_acc limit 0.67 m/s^2: 0.672 at
# 100 km/h, under it from about 139 km/h): the explorer says where it passes from, as sweep
cp scenes/default.scene "$tmp/lowfail.scene"
printf '\n[criteria]\ndeck_acc = 0.67 m/s^2\n' >>"$tmp/lowfail.scene"
"$maglev" sweep "$tmp/lowfail.scene" --speed 100:700:10 --csv "$tmp/lowfail.csv" -q 2>/dev/null
tui lowfail "$tmp/lowfail.scene" <<'EOF'
key 3
wait
EOF
check_showing "sweep failing at its first speed, passing later: 'allowed v >= X: deck_acc passes from there', X as maglev sweep's" \
	"$tmp/lowfail.txt" /usr/bin/python3 -c "
import re, sys
m = re.search(r'^# allowed: run\.speed >= \S+ m/s \((\S+) km/h\): deck_acc passes from there', open('$tmp/lowfail.csv').read(), re.M)
# the panel's text, wrapped: each line after its first '│' (the panel's edge) joined
text = ' '.join(l.split('│', 1)[-1].strip() for l in open('$tmp/lowfail.txt'))
sys.exit(not (m and ('allowed v >= %.4g km/h: deck_acc passes from there, fails below' % float(m.group(1))) in text))"
cat >"$tmp/marks.py" <<'PY'
import csv, sys
screen = open(sys.argv[1], encoding='utf-8').read().split('\n')
axis = next(l for l in screen if 'v [km/h]' in l)
c0 = axis.index('100', 36); c1 = axis.rindex('700') + 2     # the canvas's first, last column
w = c1 - c0 + 1
col = lambda v: c0 + round((v - 100) / 600 * (2 * w - 1)) // 2   # braille: 2 dots a cell
rows = [r for r in csv.reader(open(sys.argv[2])) if r and not r[0].startswith('#')]
h = rows[0]; uses = [i for i, n in enumerate(h) if n.startswith('use_') and n != 'use_governing [%]']
fail = {col(float(r[1]) * 3.6) for r in rows[1:] if any(float(r[i]) > 100 for i in uses)}
bottom = screen[screen.index(axis) - 1]
marks = {k for k, ch in enumerate(bottom) if ch == '!'}
# the marker down both strips (a_v, a_deck: below each title and its letters' row), but
# where the curve crosses it (a braille cell wins over it)
titles = [k for k, l in enumerate(screen) if 'a_v [m/s^2]' in l or 'a_deck [m/s^2]' in l]
down = [screen[k][col(370.681)] for k in range(titles[0], screen.index(axis))
        if k not in titles and k - 1 not in titles]
line = all(c == '│' or 0x2800 <= ord(c) <= 0x28ff for c in down) and down.count('│') >= 2  # 2 rows a strip at 80x24
print(sorted(marks), sorted(fail), line)
sys.exit(not (marks == fail and line and len(fail) > 5))
PY
check_showing "sweep: │ at 370.7 km/h down each strip, ! under each failing point of the CSV's" \
	"$tmp/sweepfull.txt" /usr/bin/python3 "$tmp/marks.py" "$tmp/sweepfull.txt" "$tmp/answer.csv"

# --- a sweep of two keys: a heat map, the values under the cursor (the criteria off: the
# levels alone; their marks below)
nocrit="--set criteria.deck_acc=none --set criteria.body_acc=none --set criteria.sperling=none --set criteria.gap_min=none"
# shellcheck disable=SC2086
tui heat scenes/default.scene $nocrit <<'EOF'
key w C-u
type run.speed=100:700:20 vehicle.gap=8:14:1
key Enter
wait
key , , , , , , , , , , , , , , , , < < < < < < < < . . . >
EOF
check_showing "heat map: two keys, the grid's runs" "$tmp/heat.txt" \
	has "$tmp/heat.txt" "v x gap (31 x 7): 217/217 runs in"
# to the first cell (100 km/h, 8 mm), then three steps along v and one along the gap
want=$("$maglev" run scenes/default.scene --set run.speed=160km/h --set vehicle.gap=9mm \
	--json "$tmp/heat.json" >/dev/null 2>&1 && tr -d ' \n' <"$tmp/heat.json" |
	sed -n 's/.*"peaks":{"body_acc":{"value":\([-0-9.e+]*\).*/\1/p')
want=$(printf '%.4g' "${want#-}")
check_showing "heat map: the value under the cursor is the run's ($want m/s^2 by maglev run)" \
	"$tmp/heat.txt" has "$tmp/heat.txt" "v 160 km/h, gap 9 mm: a_v $want m/s^2"
check_showing "heat map: the gap's values up the left, 14 mm on top" "$tmp/heat.txt" \
	hasre "$tmp/heat.txt" "│ +14 [·░▒▓█]+"
check_showing "heat map: 8 mm at the bottom" "$tmp/heat.txt" hasre "$tmp/heat.txt" "│ +8 [·░▒▓█]+"
# a_v grows with speed at every gap (the strips of a one-key sweep show it): coldest left, hottest right
check_showing "heat map: the coldest glyph at 100 km/h, the hottest at 700 km/h" \
	"$tmp/heat.txt" hasre "$tmp/heat.txt" "│ +11 ·+[·░▒▓]*█+$"
check_showing "heat map: the scale says each level's lower bound and the top, with the unit" \
	"$tmp/heat.txt" hasre "$tmp/heat.txt" "│·[0-9.]+ ░[0-9.]+ ▒[0-9.]+ ▓[0-9.]+ █[0-9.]+ to [0-9.]+ m/s\^2"
check_showing "heat map without criteria: no cell fails, nothing allowed but everything" "$tmp/heat.txt" \
	bash -c "! grep -q '[0-9] [·░▒▓█]*[!│]' '$tmp/heat.txt'"
# the criteria on: each row's allowed speed and failing cells, as maglev sweep finds them
tui heatcrit scenes/default.scene <<'EOF'
key w C-u
type run.speed=100:700:20 vehicle.gap=8:14:1
key Enter
wait
key , , , , , , , , , , , , , , , , < < < < < < < < . . . >
EOF
"$maglev" sweep scenes/default.scene --over vehicle.gap=8:14:1 --speed 100:700:20 --csv "$tmp/heat.csv" -q
cat >"$tmp/heatrow.py" <<'PY'
import re, sys
screen = open(sys.argv[1], encoding='utf-8').read()
m = re.search(r'^# allowed: at vehicle\.gap = 0\.009 m \(9 mm\): run\.speed first fails at \S+ m/s \((\S+) km/h\)',
              open(sys.argv[2]).read(), re.M)
sys.exit(not (m and ('│! fails, │ allowed: at gap 9, v = %.4g km/h' % float(m.group(1))) in screen))
PY
check_showing "heat map: the cursor's row's allowed speed, as maglev sweep's line for gap 9 mm" \
	"$tmp/heatcrit.txt" /usr/bin/python3 "$tmp/heatrow.py" "$tmp/heatcrit.txt" "$tmp/heat.csv"
cat >"$tmp/heatcells.py" <<'PY'
import csv, re, sys
screen = open(sys.argv[1], encoding='utf-8').read().split('\n')
rows = [r for r in csv.reader(open(sys.argv[2])) if r and not r[0].startswith('#')]
h = rows[0]; uses = [i for i, n in enumerate(h) if n.startswith('use_') and n != 'use_governing [%]']
ok = True
for g in range(8, 15):
    line = next(l for l in screen if re.search(r'│ +%d [·░▒▓█!│]' % g, l))
    cells = line.split(' %d ' % g, 1)[1][:31]
    fails = [any(float(r[i]) > 100 for i in uses) for r in rows[1:]
             if abs(float(r[1]) - g / 1000) < 1e-9]
    first = fails.index(True) if True in fails else None
    want = ''.join('!' if f else '│' if first is not None and k == first - 1 else '.'
                   for k, f in enumerate(fails))
    got = ''.join(c if c in '!│' else '.' for c in cells)
    ok &= got == want
    print(g, got, want)
sys.exit(not ok)
PY
check_showing "heat map: a failing cell is '!', the last passing before it '│', row by row as the CSV" \
	"$tmp/heatcrit.txt" /usr/bin/python3 "$tmp/heatcells.py" "$tmp/heatcrit.txt" "$tmp/heat.csv"

# --- the elevation view (key 4): the settled girders and the car, read from the braille dots
py=/usr/bin/python3
[ -x "$py" ] || py=python3
tui elev scenes/default.scene <<'EOF'
wait
key 4
EOF
check_showing "elevation: its tab is the active one" "$tmp/elev.txt" hasre "$tmp/elev.txt" '4 elev +5 loop +6 modes +\? help'
check_showing "elevation: the readout, and the scales under it" "$tmp/elev.txt" \
	hasre "$tmp/elev.txt" '^t 2\.925 s +x 325\.0 m +span 12 +keys'
check_showing "elevation: the route's ends on its axis" "$tmp/elev.txt" hasre "$tmp/elev.txt" '^-25 m +x along the route.* 325 m$'
mm=$("$py" tests/tui_elev.py "$tmp/elev.txt" readout mm)
settled=$("$py" tests/tui_elev.py "$tmp/elev.txt" readout settled)
d0=$("$py" tests/tui_elev.py "$tmp/elev.txt" deck 0)
d6=$("$py" tests/tui_elev.py "$tmp/elev.txt" deck 145)
# the bowl settles support 6 (x = 150 m) by 100 mm, support 5 by 50 (1 - cos(150 deg)) =
# 93.30 mm (docs/model.md sec. 2.2), support 0 not at all: 5 m before support 6 (clear of its
# joint) the static line is 98.66 mm down, in dots of the settled line
check_showing "elevation: the girder 5 m before the most settled pier is $((d6 - d0)) dots lower than over pier 0 (98.66 mm at $settled mm a dot, +-1.5)" \
	"$tmp/elev.txt" awk -v d="$((d6 - d0))" -v mm="$settled" 'BEGIN { p = 98.66 / mm; exit !(d > p - 1.5 && d < p + 1.5) }'
tui elev_mid scenes/default.scene <<'EOF'
wait
key 4
key , , , , , , , , , , , , , , , , , , , , , , , , , , , , , ,
EOF
x=$("$py" tests/tui_elev.py "$tmp/elev_mid.txt" readout x)
front=$("$py" tests/tui_elev.py "$tmp/elev_mid.txt" car_front)
# within a magnet spacing (25/7 m: the front mark may sit under the body's end) and a cell
check_showing "elevation: scrubbed to x = $x m, the car's front mark is drawn at $front m" \
	"$tmp/elev_mid.txt" awk -v a="$x" -v b="$front" 'BEGIN { exit !((a - b) ^ 2 < 6.0 ^ 2) }'
check_showing "elevation: scrubbed, not live" "$tmp/elev_mid.txt" hasre "$tmp/elev_mid.txt" '^-25 m +x along the route +325 m$'
tui elev_zoom scenes/default.scene <<'EOF'
wait
key 4
key +
EOF
mm2=$("$py" tests/tui_elev.py "$tmp/elev_zoom.txt" readout mm)
check_showing "elevation: + doubles the magnification ($mm -> $mm2 mm a dot)" "$tmp/elev_zoom.txt" \
	awk -v a="$mm" -v b="$mm2" 'BEGIN { exit !(b / a > 0.49 && b / a < 0.51) }'

# --- 80 columns: a resolved value shortened to fit, messages whole, the compare legend and axis
tui ki80 scenes/default.scene <<'EOF'
wait
key /
type controller.ki
key Enter
EOF
check_showing "80x24: ki's resolved value is shown, shortened to fit" "$tmp/ki80.txt" hasre "$tmp/ki80.txt" '^>ki +(auto )?= 5\.655 V\*m/\(A\*s\)'
tui pin80 scenes/default.scene <<'EOF'
wait
key c
EOF
check_showing "80x24: the pin message whole" "$tmp/pin80.txt" has "$tmp/pin80.txt" "run 1 pinned: the next run draws over it, 2 lists the differences, C unpins"
tui cmp80 scenes/default.scene <<'EOF'
wait
key c
key /
type run.speed
key Enter Enter
type 300 km/h
key Enter
wait
EOF
check_showing "compare: a legend names the colours" "$tmp/cmp80.txt" hasre "$tmp/cmp80.txt" '── run 2 \(now\) +── run 1 \(pinned\)'
check_showing "compare: the axis spans the longer run (3.9 s at 300 km/h)" "$tmp/cmp80.txt" hasre "$tmp/cmp80.txt" '│t \[s\] +0 .* 3\.9$'
check_showing "the time axis has ticks between its ends" "$tmp/cmp80.txt" hasre "$tmp/cmp80.txt" '│t \[s\] +0 +1 +2 +3 +3\.9$'
tui cmpk80 scenes/default.scene <<'EOF'
wait
key c
key /
type vehicle.gap
key Enter Enter
type 20 mm
key Enter
wait
key 2
EOF
check_showing "peaks: no difference shown as -0.0 %" "$tmp/cmpk80.txt" bash -c "! grep -q -- '-0\.0 %' '$tmp/cmpk80.txt' && grep -q ' 0\.0 %' '$tmp/cmpk80.txt'"

# --- the loop view (key 5): the margins are the ones maglev bode computes, the locus crosses at K_cr
tui loop5 scenes/default.scene --set controller.gap_gain=10 --set controller.rate_gain=0 <<'EOF'
wait
key 5
wait
EOF
"$maglev" bode default --set controller.gap_gain=10 --set controller.rate_gain=0 >"$tmp/bode5.txt"
g1=$(sed -n '/open loop L(s)/,/^$/p' "$tmp/bode5.txt" | sed -n 's/.*gain margin   \(x[0-9.]* ([-+0-9.]* dB) at [0-9.]* Hz\).*/\1/p')
g2=$(sed -n '/every magnet/,$p' "$tmp/bode5.txt" | sed -n 's/.*gain margin   \(x[0-9.]* ([-+0-9.]* dB) at [0-9.]* Hz\).*/\1/p')
check_showing "loop view: magnet 1's gain margin is maglev bode's ($g1)" "$tmp/loop5.txt" test -n "$g1" -a "$(grep -cF "gain margin $g1" "$tmp/loop5.txt")" -eq 1
check_showing "loop view: every loop's margin is maglev bode's ($g2)" "$tmp/loop5.txt" test -n "$g2" -a "$(grep -cF "every loop together: gain margin $g2" "$tmp/loop5.txt")" -eq 1
check_showing "loop view: a Bode plot and a root locus in braille" "$tmp/loop5.txt" \
	bash -c "grep -q 'gain \[dB\] and phase \[deg\]' '$tmp/loop5.txt' && grep -q 'every loop (k)' '$tmp/loop5.txt' && grep -q $'\xe2\xa3' '$tmp/loop5.txt'"
tui loop5r scenes/default.scene --set controller.gap_gain=10 --set controller.rate_gain=0 <<'EOF'
wait
key 5
wait
key g
wait
EOF
kcr=$("$maglev" tune default --method poles | sed -n 's/.*K_cr = \([0-9.]*\) 1\/m.*/\1/p' | head -1)
up=$(sed -n 's/.*every loop together: gain margin x\([0-9.]*\) .*/\1/p' "$tmp/loop5r.txt")
check_showing "loop view, rigid (g): the locus crosses the axis at x$up = tune's K_cr $kcr / 10 (4 digits)" "$tmp/loop5r.txt" \
	awk -v u="$up" -v k="$kcr" 'BEGIN { exit !(u * 10 / k > 0.9995 && u * 10 / k < 1.0005) }'
check_showing "loop view, rigid: says so" "$tmp/loop5r.txt" has "$tmp/loop5r.txt" "rigid guideway (g)"

tui loop5k scenes/default.scene --set controller.gap_gain=10 --set controller.rate_gain=0 <<'EOF'
wait
key 5
wait
key g
wait
key k
wait
key k
wait
key k
wait
EOF
ax=$(sed -n 's/.*locus of a_p (k): axis at x\([0-9.]*\).*/\1/p' "$tmp/loop5k.txt")
# a_p alone here is tune's configuration (a_d = 0): its crossing is K_cr / a_p; read off a
# log grid of 15 gains a decade, interpolated: within 2 %
check_showing "loop view: the locus of a_p alone (k) crosses the axis at x$ax = tune's K_cr $kcr / 10 (2 %)" "$tmp/loop5k.txt" \
	awk -v u="$ax" -v k="$kcr" 'BEGIN { exit !(u * 10 / k > 0.98 && u * 10 / k < 1.02) }'

# --- the modes view (key 6): the girder's modes as maglev modes lists them, the poles as maglev poles
tui modes6 scenes/default.scene <<'EOF'
wait
key 6
EOF
f1=$("$maglev" modes default | awk '$1 == "1" { printf "%.4g", $2; exit }')
check_showing "modes view: girder 6's first mode at maglev modes' f1 ($f1 Hz), symmetric" "$tmp/modes6.txt" \
	has "$tmp/modes6.txt" "mode 1  $f1 Hz  symmetric"
fh=$("$maglev" poles default | awk '/frame heave/ && /oscillation/ { printf "%.4g", $4 + 0; exit }')
check_showing "modes view: the frame-heave pole's f_n is maglev poles' ($fh Hz)" "$tmp/modes6.txt" \
	hasre "$tmp/modes6.txt" " $fh +0\.627  frame heave"

# a train's modes view: the whole train's poles, the coupler's mode named (a copy of the scene)
cp scenes/default.scene "$tmp/train2.scene"
printf '\n[train]\ncars = 2\ncoupler_stiffness = 500 kN/m\ncoupler_damping = 20 kN*s/m\n' >>"$tmp/train2.scene"
tui modes6t "$tmp/train2.scene" <<'EOF'
wait
key 6
EOF
fc=$("$maglev" poles "$tmp/train2.scene" | awk '/oscillation: coupler 1/ { printf "%.4g", $4 + 0; exit }')
check_showing "modes view of 2 coupled cars: says it is the train's" "$tmp/modes6t.txt" \
	has "$tmp/modes6t.txt" "poles of 2 coupled cars"
check_showing "modes view of 2 coupled cars: the coupler mode at maglev poles' f_n ($fc Hz)" "$tmp/modes6t.txt" \
	hasre "$tmp/modes6t.txt" " $fc +0\.52 1-2 +coupler 1$"
check_showing "modes view of 2 coupled cars: the frame heave named by both cars" "$tmp/modes6t.txt" \
	hasre "$tmp/modes6t.txt" " 6\.368 +0\.63 1-2 +frame heave$"

tui sweepkey scenes/default.scene <<'EOF'
key w C-u
type vehicle.gap=10:20:2.5
key Enter
wait
EOF
check_showing "sweep: any numeric key, in its shown unit (w vehicle.gap=10:20:2.5)" "$tmp/sweepkey.txt" \
	has "$tmp/sweepkey.txt" "vehicle.gap 10:20:2.5 mm: 5/5 runs"
check_showing "sweep: the axis names the key and its unit" "$tmp/sweepkey.txt" has "$tmp/sweepkey.txt" "vehicle.gap [mm]"
# the gap trap (docs/model.md M-5.3, sec. 9.2c): auto gains retune at every gap, nothing
# changes and the view says why; "hold" in the prompt keeps the base scene's gains
tui gapnote scenes/default.scene --set run.speed=300km/h <<'EOF'
key w C-u
type vehicle.gap=10:20:5
key Enter
wait
EOF
check_showing "sweep: a gap sweep with auto gains says why nothing changes" "$tmp/gapnote.txt" \
	has "$tmp/gapnote.txt" "│note: vehicle.gap: auto gains retune with it;"
check_showing "sweep: ... and how to hold them" "$tmp/gapnote.txt" \
	has "$tmp/gapnote.txt" "│--hold-gains keeps the base scene's (w: add"
tui gapheat scenes/default.scene --set run.speed=300km/h <<'EOF'
key w C-u
type run.speed=300:350:50 vehicle.gap=10:20:5
key Enter
wait
EOF
check_showing "heat map: the same note for its gap axis" "$tmp/gapheat.txt" \
	has "$tmp/gapheat.txt" "│note: vehicle.gap: auto gains retune with it;"
check_showing "heat map: not for its speed axis" "$tmp/gapheat.txt" \
	bash -c "! grep -q 'note: run.speed' '$tmp/gapheat.txt'"
tui gaphold scenes/default.scene --set run.speed=300km/h <<'EOF'
key w C-u
type vehicle.gap=10:20:5 hold
key Enter
wait
EOF
check_showing "sweep: hold in the prompt holds the gains, said in the header" "$tmp/gaphold.txt" \
	has "$tmp/gaphold.txt" "vehicle.gap 10:20:5 mm, gains held: 3/3 runs"
check_showing "sweep: held, no note" "$tmp/gaphold.txt" bash -c "! grep -q 'note:' '$tmp/gaphold.txt'"
# maglev sweep --hold-gains: a_v 0.329489 m/s^2 at 20 mm (test_sweep_gains), auto 0.324255
check_showing "sweep: held, a_v reaches maglev sweep --hold-gains' 0.3295 at 20 mm" \
	"$tmp/gaphold.txt" has "$tmp/gaphold.txt" "max 0.3295 at 20 mm"
"$maglev" sweep default --over vehicle.gap=10:20:2.5mm --csv "$tmp/gap.csv" --quiet
want=$(awk -F, 'NR > 1 && $1 !~ /^#/ { a = $8 < 0 ? -$8 : $8; if (a > m) { m = a; v = $2 } } END { printf "%.4g at %g mm", m, v * 1000 }' "$tmp/gap.csv")
check_showing "sweep: its peak is maglev sweep's ($want)" "$tmp/sweepkey.txt" has "$tmp/sweepkey.txt" "max $want"
tui sweepbad scenes/default.scene <<'EOF'
key w C-u
type controller.law=1:2:1
key Enter
EOF
check_showing "sweep: a key that is not a number is refused, named" "$tmp/sweepbad.txt" \
	has "$tmp/sweepbad.txt" "sweep: controller.law is not a numeric key"

# --- the help screen lists the keys
tui help scenes/default.scene <<'EOF'
key ?
EOF
check_showing "help: its title" "$tmp/help.txt" has "$tmp/help.txt" "keys (q quits, ? goes back)"
for k in "Enter e" "undo" "tune (Ziegler-Nichols)" "pin to compare; unpin" "car shown (a train)" "render; again: stop" "quit"; do
	check_showing "help lists: $k" "$tmp/help.txt" has "$tmp/help.txt" "$k"
done

# --- ASCII when the locale is not UTF-8
LC_ALL=C tui ascii scenes/default.scene <<'EOF'
wait
EOF
check_showing "C locale: only ASCII on screen" "$tmp/ascii.txt" bash -c "! LC_ALL=C grep -q '[^ -~]' '$tmp/ascii.txt'"
check_showing "C locale: an ASCII plot" "$tmp/ascii.txt" hasre "$tmp/ascii.txt" "[|'_-]{3}"
check_showing "C locale: the panel separator" "$tmp/ascii.txt" hasre "$tmp/ascii.txt" '^\[guideway\] +\|route'

# --- larger terminals use the space; a resize redraws
tui big scenes/default.scene --size 200x72 <<'EOF'
wait
EOF
check_showing "200x72: 72 lines" "$tmp/big.txt" test "$(wc -l <"$tmp/big.txt")" -eq 72
check_showing "200x72: every section of the panel at once" "$tmp/big.txt" hasre "$tmp/big.txt" '^\[run\]'
check_showing "200x72: full channel labels" "$tmp/big.txt" has "$tmp/big.txt" "a_v [m/s^2] car body acceleration"
tui resize scenes/default.scene <<EOF
wait
resize 120 40
dump $tmp/resized.txt
resize 80 24
EOF
check_showing "resize: 40 lines at 120x40" "$tmp/resized.txt" test "$(wc -l <"$tmp/resized.txt")" -eq 40
check_showing "resize: the title reaches the new right edge" "$tmp/resized.txt" \
	hasre "$tmp/resized.txt" '^ maglev .{100,}\? help$'
check_showing "resize: back at 80x24" "$tmp/resize.txt" test "$(wc -l <"$tmp/resize.txt")" -eq 24

# --- smaller than the layout (80x19): only a centred message, and keys other than q do nothing
tui small scenes/default.scene --size 40x10 <<EOF
key j j Right Enter
dump $tmp/small_40x10.txt
resize 80 24
EOF
check_showing "40x10: the smallest size and this one" "$tmp/small_40x10.txt" \
	bash -c "grep -Eq '^ +maglev needs at least 80x19\$' '$tmp/small_40x10.txt' && grep -Eq '^ +\(this is 40x10\)\$' '$tmp/small_40x10.txt'"
check_showing "40x10: centred" "$tmp/small_40x10.txt" hasre "$tmp/small_40x10.txt" '^ {12}\(this is 40x10\)$'
check_showing "40x10: the keys changed nothing" "$tmp/small.txt" \
	bash -c "grep -Eq '^>spans +12 ' '$tmp/small.txt' && ! grep -Fq '[modified]' '$tmp/small.txt'"
tui tiny scenes/default.scene --size 1x1 <<'EOF'
wait
EOF
check_showing "1x1: one cell" "$tmp/tiny.txt" test "$(cat "$tmp/tiny.txt")" = m

# --- a list as long as it gets (201 supports): edited whole; a paste too long is refused in sight
"$maglev" check scenes/default.scene --set guideway.spans=200 --set settlement.profile=list \
	--set "settlement.supports=$(for i in $(seq 0 199); do printf '%s mm, ' "$i"; done)200 mm" \
	--write "$tmp/long.scene" >/dev/null
tui long_list "$tmp/long.scene" <<EOF
key /
type settlement.supports
key Enter Enter End BS BS BS BS BS BS
type 250 mm
key Enter
key s C-u
type $tmp/long_saved.scene
key Enter
EOF
check_showing "201 supports: the last one edited and saved" "$tmp/long_list.txt" \
	bash -c "awk '/^supports/,/^\$/' '$tmp/long_saved.scene' | grep -q '199 mm, 250 mm\$'"
tui paste scenes/default.scene <<EOF
key /
type run.speed
key Enter Enter
type $(head -c 1500 /dev/zero | tr '\0' 7)
key Enter
EOF
check_showing "a paste of 1500 digits: refused with the reason in sight" "$tmp/paste.txt" \
	hasre "$tmp/paste.txt" '^run\.speed = \(1500 characters\) refused: it is beyond what a double holds'

# --- render: started in the background, or the build says it has none
tui render scenes/tr06.scene --set controller.law=flux-gap <<EOF
key R C-u
type $tmp/frames overview
key Enter
wait render
EOF
check_showing "render: the status line reports it" "$tmp/render.txt" \
	hasre "$tmp/render.txt" '^render (done: [1-9][0-9]* frames \(overview view\),|failed \(exit [0-9]+\): |: this maglev was built without the renderer)'
if grep -q '^render done' "$tmp/render.txt"; then
	check_showing "render: it names where the video command is" "$tmp/render.txt" has "$tmp/render.txt" "video command in ffmpeg.txt of"
	check "render: ffmpeg.txt holds the renderer's ffmpeg command for those frames" \
		grep -q "^ffmpeg .*$tmp/frames/frame_%05d.png" "$tmp/frames/ffmpeg.txt"
fi

# --- the command line around it
"$maglev" tui scenes/default.scene </dev/null >"$tmp/noterm.out" 2>&1
check_showing "no terminal, no script: exit 2" "$tmp/noterm.out" test $? -eq 2
check_showing "no terminal: says how to run headless" "$tmp/noterm.out" has "$tmp/noterm.out" "needs a terminal"
printf 'key Bogus\n' >"$tmp/bad.keys"
"$maglev" tui scenes/default.scene --script "$tmp/bad.keys" >"$tmp/badkeys.out" 2>&1
check_showing "a bad key script: its line, exit 2" "$tmp/badkeys.out" \
	bash -c "[ $? -eq 2 ] && grep -q 'bad.keys:1: unknown key' '$tmp/badkeys.out'"

# --- UTF-8 typed, as scene files and --set take it: kept whole, moved over and deleted by character
tui micro scenes/default.scene <<EOF
key /
type guideway.span_length
key Enter Enter
type 3µ
key Left
type 0
key End
type m
dump $tmp/micro_typing.txt
key Enter
dump $tmp/micro_refused.txt
key Enter
key BS BS
type  m
key Enter
EOF
check_showing "UTF-8: µ shown in the editor, the 0 typed before it" "$tmp/micro_typing.txt" \
	hasre "$tmp/micro_typing.txt" '^>span_length +30µm'
check_showing "UTF-8: 30µm is 3e-05 m, refused below the 1 m minimum, shown as typed" \
	"$tmp/micro_refused.txt" has "$tmp/micro_refused.txt" "guideway.span_length = 30µm refused (still 25 m)"
check_showing "UTF-8: Backspace deletes µ whole, then 30 m is accepted" "$tmp/micro.txt" \
	has "$tmp/micro.txt" "guideway.span_length = 30 m (was 25 m)"
tui nbsp scenes/default.scene <<EOF
key /
type vehicle.gap
key Enter Enter
type 30$(printf '\xc2\xa0')mm
dump $tmp/nbsp_typing.txt
key Enter
EOF
check_showing "UTF-8: a no-break space typed is kept in the editor" "$tmp/nbsp_typing.txt" \
	has "$tmp/nbsp_typing.txt" "30$(printf '\xc2\xa0')mm"
check_showing "UTF-8: ... and is a space to the unit parser" "$tmp/nbsp.txt" \
	has "$tmp/nbsp.txt" "vehicle.gap = 30 mm (was 15 mm)"
LC_ALL=C tui micro_c scenes/default.scene <<'EOF'
key /
type guideway.span_length
key Enter Enter
type 30 µm
key Enter
EOF
check_showing "C locale: µ shown as ? but kept (refused as 3e-05 m, not taken as 30 m)" "$tmp/micro_c.txt" \
	has "$tmp/micro_c.txt" "guideway.span_length = 30 ?m refused (still 25 m)"

# --- key scripts: only regular files of at most 1 MiB; a line too long is an error at its line
script_refused() { # NAME SCRIPT MESSAGE: exit 2 within 5 s, the message on stderr
	timeout 5 "$maglev" tui scenes/default.scene --script "$2" >"$tmp/refused.out" 2>&1
	local rc=$?
	if [ $rc -eq 2 ] && said "$3" "$tmp/refused.out"; then ok "$1: exit 2, says why"; else
		bad "$1: exit 2, says why (got $rc)" "$tmp/refused.out"; fi
}
script_refused "script /dev/zero" /dev/zero "/dev/zero: not a regular file"
script_refused "script a folder" "$tmp" "$tmp: a folder, not a key script"
mkfifo "$tmp/fifo.keys"
script_refused "script a FIFO nobody writes" "$tmp/fifo.keys" "fifo.keys: not a regular file"
head -c $((1024 * 1024 + 1)) /dev/zero | tr '\0' '#' >"$tmp/huge.keys"
script_refused "script over 1 MiB" "$tmp/huge.keys" "huge.keys: 1048577 bytes: a key script is at most 1 MiB"
{
	echo wait
	echo '# fine'
	printf 'type %s\n' "$(head -c 2100 /dev/zero | tr '\0' 7)"
	echo wait
} >"$tmp/longline.keys"
script_refused "a script line of 2105 bytes" "$tmp/longline.keys" "longline.keys:3: a line of 2105 bytes: at most 2047"
printf 'wait\ntype 30 \xb5m\n' >"$tmp/latin1.keys"
script_refused "type in Latin-1, not UTF-8" "$tmp/latin1.keys" "latin1.keys:2: type: not UTF-8 text (byte 0xb5 at column 4)"

# --- an output that is an input is refused before anything runs: the scene and the script stay
cp scenes/default.scene "$tmp/mine.scene"
printf 'key Right\n' >"$tmp/mine.keys"
for target in scene keys; do
	"$maglev" tui "$tmp/mine.scene" --script "$tmp/mine.keys" --dump "$tmp/mine.$target" \
		>"$tmp/dump_$target.out" 2>&1
	rc=$?
	what="the key script"
	[ $target = scene ] && what="the scene being read"
	check_showing "--dump onto $what: exit 2, says so" "$tmp/dump_$target.out" \
		bash -c "[ $rc -eq 2 ] && grep -Fq -- '--dump $tmp/mine.$target: that is $what' '$tmp/dump_$target.out'"
done
check_showing "--dump onto its inputs: the scene untouched" "" cmp -s scenes/default.scene "$tmp/mine.scene"
check_showing "--dump onto its inputs: the script untouched" "" test "$(cat "$tmp/mine.keys")" = "key Right"
printf 'key Right\ndump %s\n' "$tmp/mine.scene" >"$tmp/dumps_scene.keys"
"$maglev" tui "$tmp/mine.scene" --script "$tmp/dumps_scene.keys" >"$tmp/dumps.out" 2>&1
check_showing "a script's dump onto the scene: exit 2, at its line" "$tmp/dumps.out" \
	bash -c "[ $? -eq 2 ] && grep -Fq 'dumps_scene.keys:2: dump $tmp/mine.scene: that is the scene being read' '$tmp/dumps.out'"
check_showing "a script's dump onto the scene: the scene untouched" "" cmp -s scenes/default.scene "$tmp/mine.scene"

# --- a rail that takes ~20 s to make (1e5 waves down to 2 cm): five quick edits, then q q.
# A new run supersedes the old at once, the runs of one rail share its making (one at a
# time), and quitting does not wait for it.  The bound, 2 s (times valgrind's slow-down) on
# top of the script's own 1.5 s of sleep: start-up and keys take ~0.1 s here, the synthesis
# ~20 s, and before the fix the process took ~100 s to end; ten times what it needs, ten
# times below what it guards against.
"$maglev" check scenes/default.scene --set irregularity.waves=100000 \
	--set irregularity.wavelength_min=0.02m --set run.dt=0.02ms --write "$tmp/rich.scene" >/dev/null
cat >"$tmp/rich5.keys" <<EOF
key /
type run.speed
key Enter
key Right Right Right Right Right
dump $tmp/rich_mid.txt
sleep 1500
dump $tmp/rich_late.txt
key q q
EOF
slow=${MAGLEV_VALGRIND:+20} # meson test --setup valgrind: ~20 times slower
slow=${slow:-1}
t0=${EPOCHREALTIME/./}
"$maglev" tui "$tmp/rich.scene" --script "$tmp/rich5.keys" 2>"$tmp/rich5.err" &
rpid=$!
threads=
for _ in $(seq 100); do [ -s "$tmp/rich_mid.txt" ] && break; sleep 0.05; done
sleep 0.5 # the superseded runs are told at once; their threads end within milliseconds
[ -d "/proc/$rpid/task" ] && threads=$(find "/proc/$rpid/task" -mindepth 1 -maxdepth 1 | wc -l)
wait "$rpid"
rc=$?
ms=$(((${EPOCHREALTIME/./} - t0) / 1000))
check_showing "rich rail, 5 edits, q q: exit 0" "$tmp/rich5.err" test $rc -eq 0
check_showing "rich rail: 5 edits, 1.5 s asleep, q q: out in $ms ms (< 1500 + $((2000 * slow)) ms)" "" \
	test "$ms" -lt $((1500 + 2000 * slow))
check_showing "rich rail: the newest run (6) makes the rail table" "$tmp/rich_late.txt" \
	hasre "$tmp/rich_late.txt" '^run 6: making the rail table, [0-9]+%'
if [ -n "$threads" ]; then
	check_showing "rich rail: one rail in the making: 3 threads (UI, its maker, run 6), got $threads" "" \
		test "$threads" -le 3
fi

# --- one number everywhere (docs/model.md sec. 9.4, 9.1b): the a_deck strip's peak is the
# run's (the largest over the spans, taken between steps), on the default scene and on
# continuous girders of 3 (settled); the peaks view of car 2 gives its own front; the sweep
# view's span f1 is the girder's
run_deck() { # SCENE ARGS...: maglev run's largest |a_deck| over the spans as "V T J"
	"$maglev" run "$@" | "$py" -c "
import re, sys
rows = [l.split() for l in sys.stdin if re.match(r'^  \d+ +[-0-9.]+ +[-0-9.]+ +[0-9.]+ +[-0-9.]+ +[-0-9.]+ ', l)]
r = max(rows, key=lambda r: abs(float(r[5])))
print(r[5], r[6], r[0])"
}
# the strip gives 4 digits, the run's table 4 decimals: the same number when they differ by
# no more than half a unit of the last digit of each
same_deck() { # SCREEN "V T J"
	"$py" -c "
import re, sys
v, t, j = sys.argv[2].split()
m = re.search(r'peak (-?[0-9.]+) at ([0-9.]+) s, span ([0-9]+)', open(sys.argv[1]).read())
if not m:
    sys.exit(1)
sv, st, sj = m.groups()
tol = 0.5 * 10.0 ** -len(sv.split('.')[1]) + 0.5e-4 + 1e-12
sys.exit(0 if abs(float(sv) - float(v)) <= tol and abs(float(st) - float(t)) <= 5e-4 + 1e-12 and sj == j else 1)" "$1" "$2"
}
for girders in 1 3; do
	tui "deck_$girders" scenes/default.scene --set guideway.continuous=$girders --size 120x50 <<'EOF'
wait
EOF
	want=$(run_deck scenes/default.scene --set guideway.continuous=$girders)
	check_showing "a_deck strip, girders of $girders: the run's peak (V t span: $want)" \
		"$tmp/deck_$girders.txt" same_deck "$tmp/deck_$girders.txt" "$want"
done
"$maglev" run scenes/default.scene --set train.cars=2 --set run.speed=250km/h --json "$tmp/car2.json" -q
# car 2 is this run's worst (maglev run headlines it): the explorer shows it at the run's end
tui car2 scenes/default.scene --set train.cars=2 --set run.speed=250km/h --size 120x40 <<'EOF'
wait
key 2
EOF
for peak in body_acc:"car body acceleration" frame_acc:"frame acceleration" gap_min:"minimum gap"; do
	# car 2's front is the train's, v t, less l + car_gap = 26 m
	want=$("$py" -c "
import json; p = json.load(open('$tmp/car2.json'))['cars'][1]['peaks']['${peak%%:*}']
print('%.4f %8.2f' % (p['t'], 250 / 3.6 * p['t'] - 26.0))")
	check_showing "peaks view, car 2: ${peak#*:} at car 2's own front, v t - 26 m ($want)" "$tmp/car2.txt" \
		hasre "$tmp/car2.txt" "^${peak#*:} .* $want\$"
done
check_showing "peaks view, car 2: says x is its front" "$tmp/car2.txt" \
	has "$tmp/car2.txt" "car 2 of 2 ([ ] another; x: its front)"
tui sweep_girder scenes/default.scene --set guideway.spans=3 --set guideway.continuous=3 \
	--set guideway.span_lengths=20,25,20 <<'EOF'
key w C-u
type 300:500:100
key Enter
wait
EOF
check_showing "sweep view, 20/25/20 m girder: span f1 8.2 Hz, the girder's (not 10.1)" "$tmp/sweep_girder.txt" \
	hasre "$tmp/sweep_girder.txt" "│S span f1 8\.2 Hz \(f L/i\): 369"

# whole screens against their goldens: test_screens.sh (tests/screens/)

finish
