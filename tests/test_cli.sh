#!/usr/bin/env bash
# The command line as a user meets it: exit codes, messages, files left whole.
# usage: test_cli.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"

# exit codes
check "default scene completes: exit 0" exit_code 0 "$maglev" run scenes/default.scene
check "the paper's MG-1 ends in contact: exit 3" exit_code 3 "$maglev" run scenes/yau2009-mg1.scene
check "contact is reported with magnet, time, position and span" \
	grep -Eq "CONTACT: magnet [0-9]+ touched the rail at t = 0\.[0-9]+ s, x = [0-9.]+ m, span [0-9]+" "$tmp/out"
check "no arguments: usage, exit 2" exit_code 2 "$maglev"
check "unknown command: exit 2" exit_code 2 "$maglev" fly scenes/default.scene
check "missing scene file: exit 2" exit_code 2 "$maglev" run "$tmp/none.scene"
check "missing scene file: says so" grep -q "none.scene: cannot open" "$tmp/err"

# every error of a bad scene at once, compiler-style
cat >"$tmp/bad.scene" <<'EOF'
[vehicle]
gap = -10 mm
gpa = 15 mm
length = 25 kg

[run]
speed = nan
EOF
check "bad scene: exit 2" exit_code 2 "$maglev" run "$tmp/bad.scene"
check "bad scene: negative gap with its line" grep -q "bad.scene:2: vehicle.gap: must be > 0 mm" "$tmp/err"
check "bad scene: misspelt key with a suggestion" grep -q "bad.scene:3: vehicle.gpa: .*did you mean 'vehicle.gap'" "$tmp/err"
check "bad scene: wrong unit" grep -q "bad.scene:4: vehicle.length:" "$tmp/err"
check "bad scene: non-finite number" grep -q "bad.scene:7: run.speed:" "$tmp/err"
check "bad scene: all four errors reported" test "$(grep -c 'bad.scene:' "$tmp/err")" -eq 4
check "bad --set: exit 2" exit_code 2 "$maglev" run scenes/default.scene --set vehicle.magnets=1
check "one load point is refused for the ems car" \
	grep -q "vehicle.magnets: must be >= 2 for vehicle.model = ems" "$tmp/err"
printf '[vehicle]\nmodel = ems\nmagnets = 1\n' >"$tmp/one.scene"
check "one magnet with ems: exit 2" exit_code 2 "$maglev" run "$tmp/one.scene"
check "one magnet with ems: scene:line: key: message" \
	grep -q "one.scene:3: vehicle.magnets: must be >= 2 for vehicle.model = ems" "$tmp/err"
for m in force mass sprung; do
	check "vehicle.model = $m with one load point completes" exit_code 0 \
		"$maglev" run scenes/default.scene --set vehicle.model=$m --set vehicle.magnets=1
done
check "an override can complete what the file leaves inconsistent" exit_code 0 \
	"$maglev" check scenes/default.scene --set settlement.profile=list \
	--set "settlement.supports=0 mm,1 mm,2 mm,3 mm,4 mm,5 mm,6 mm,5 mm,4 mm,3 mm,2 mm,1 mm,0 mm"

# outputs
check "CSV and JSON written" exit_code 0 "$maglev" run scenes/default.scene --csv "$tmp/run.csv" --json "$tmp/run.json" --quiet
check "CSV header carries units" grep -q '^t \[s\],x_front \[m\],body_heave \[m\]' "$tmp/run.csv"
check "CSV has t = 0 and every step (2925 + header; then the # lines of the scene)" test "$(grep -vc "^#" "$tmp/run.csv")" -eq 2927
check "JSON says completed" grep -q '"outcome": "completed"' "$tmp/run.json"
check "unwritable CSV path: exit 1" exit_code 1 "$maglev" run scenes/default.scene --csv "$tmp/no/such/dir/x.csv"
check "unwritable CSV path: a clear message" grep -q "x.csv: cannot write" "$tmp/err"
check "no temporary file left behind" test -z "$(find "$tmp" -name '*.tmp.*')"

# outputs through symlinks and devices, never over them
ln -s target.csv "$tmp/link.csv"
check "a symlinked CSV is written through to its (new) target" bash -c "'$maglev' run scenes/default.scene -q --csv '$tmp/link.csv' && test -L '$tmp/link.csv' && test -s '$tmp/target.csv'"
check "a device is written in place, not replaced" bash -c "'$maglev' run scenes/default.scene -q --json /dev/null && test -c /dev/null"
if [ -c /dev/full ]; then
	check "a full disk: exit 1, said so, the device kept" bash -c "'$maglev' run scenes/default.scene -q --csv /dev/full 2>'$tmp/full.err'; [ \$? -eq 1 ] && grep -q 'write failed' '$tmp/full.err' && test -c /dev/full"
fi
interrupt TERM "[ -n \"\$(find '$tmp' -name 'term.csv.tmp.*')\" ]" 0.5 \
	"$maglev" run scenes/default.scene --set run.dt=0.01ms --csv "$tmp/term.csv" -q
check "SIGTERM of a run: exit 130" test $rc -eq 130
check "SIGTERM of a run: no CSV and no temporary file" bash -c "! test -e '$tmp/term.csv' && test -z \"\$(find '$tmp' -name 'term.csv.tmp.*')\""

# physical failures other than contact
check "a voltage limit below R0 i0 is refused" exit_code 2 "$maglev" run scenes/default.scene --set controller.voltage_limit=10V
check "a voltage limit too low to follow the rail: levitation lost, exit 5" exit_code 5 "$maglev" run scenes/default.scene --set controller.voltage_limit=30V
check "levitation lost: said with magnet, time, position and span" grep -Eq "LEVITATION LOST: the gap of magnet [0-9]+ opened to 4 h0 at t = [0-9.]+ s, x = [0-9.]+ m, span [0-9]+" "$tmp/out"
check "contact: the minimum gap reported is 0, not below" bash -c "'$maglev' run scenes/yau2009-mg1.scene | grep -Eq '^  minimum gap +magnet 1 +0 mm'"
check "contact: spans not reached say so" bash -c "'$maglev' run scenes/yau2009-mg1.scene | grep -q 'not reached'"

# a written scene reads back to the same run
check "check --write" exit_code 0 "$maglev" check scenes/yau2009-mg2.scene --set run.speed=550km/h --write "$tmp/full.scene"
"$maglev" run "$tmp/full.scene" --json "$tmp/a.json" -q >/dev/null 2>&1
"$maglev" run scenes/yau2009-mg2.scene --set run.speed=550km/h --json "$tmp/b.json" -q >/dev/null 2>&1
check "written scene gives the same run" cmp -s <(grep -v '"scene"' "$tmp/a.json") <(grep -v '"scene"' "$tmp/b.json")

check "params lists every section" bash -c "'$maglev' params | grep -q guideway.spans && '$maglev' params | grep -q run.tolerance"
check "poles of the default: stable" bash -c "'$maglev' poles scenes/default.scene | grep -q '^stable'"
check "poles of MG-1: unstable" bash -c "'$maglev' poles scenes/yau2009-mg1.scene | grep -q '^unstable'"
"$maglev" poles scenes/default.scene >"$tmp/poles.txt"
"$maglev" poles scenes/yau2009-mg1.scene >>"$tmp/poles.txt"
check "poles: damped and natural frequency columns" grep -q 'f_d \[Hz\] *f_n \[Hz\]' "$tmp/poles.txt"
# each oscillation's f_n = |lambda|/2 pi and f_d = |Im|/2 pi, from its own Re and Im (4 digits)
check "poles: f_d = |Im|/2pi and f_n = |lambda|/2pi on every oscillation" awk '
	/oscillation:/ { re = $1; im = substr($2, 3); n++
		fd = im / (2 * 3.14159265358979); fn = sqrt(re * re + im * im) / (2 * 3.14159265358979)
		if ((fd - $3) ^ 2 > (1e-3 * fd) ^ 2 || (fn - $4) ^ 2 > (1e-3 * fn) ^ 2) bad = 1 }
	END { exit bad || n < 8 }' "$tmp/poles.txt"
check "poles: real poles are said to be real, with 0 Hz, never round-off" bash -c \
	"grep -q '^ *8.23705 *0 *0 *- *- *real, diverges: moves frame pitch most' '$tmp/poles.txt' && ! grep -Eq 'e-1[0-9]' '$tmp/poles.txt' && ! grep -E '^ *-?[0-9.e+-]+ +0 ' '$tmp/poles.txt' | grep -v real"

# a train: every car's states and the couplers' (docs/model.md sec. 8.1), each pole named by car
"$maglev" poles scenes/default.scene --set train.cars=3 >"$tmp/poles3.txt"
"$maglev" poles scenes/default.scene --set train.cars=2 --set 'train.coupler_stiffness=500 kN/m' \
	--set 'train.coupler_damping=20 kN*s/m' >"$tmp/poles2c.txt"
"$maglev" poles scenes/default.scene --set train.cars=2 --set 'train.coupler_stiffness=1e5 kN/m' \
	--set 'train.coupler_damping=20 kN*s/m' >"$tmp/poles2s.txt"
"$maglev" poles scenes/default.scene >"$tmp/poles1.txt"
rows() { grep -Ec 'oscillation:|real, ' "$1"; }
check "poles of 3 uncoupled cars: 3 x one car's rows ($(rows "$tmp/poles3.txt") against $(rows "$tmp/poles1.txt"))" \
	test "$(rows "$tmp/poles3.txt")" -eq $((3 * $(rows "$tmp/poles1.txt")))
check "poles of 3 uncoupled cars: says so, 72 poles, each car's frame heave named" bash -c \
	"grep -q '72 poles in all' '$tmp/poles3.txt' && grep -q '3 independent cars' '$tmp/poles3.txt' && [ \$(grep -c 'oscillation: car [123] frame heave' '$tmp/poles3.txt') -eq 3 ]"
check "poles of 2 coupled cars, 500 kN/m, 20 kN*s/m: the coupler mode at 2.683 Hz" \
	grep -Eq -- '-8\.81605 +\+-14\.3658 +2\.286 +2\.683 +0\.5230  oscillation: coupler 1 \(cars 1-2\)' "$tmp/poles2c.txt"
check "poles of 2 cars with a 1e5 kN/m coupler: the coupler mode at 36.75 Hz" \
	grep -Eq ' 36\.75 .*oscillation: coupler 1 \(cars 1-2\)' "$tmp/poles2s.txt"

# sweep, shards and merge
check "sweep over speed: exit 0" exit_code 0 "$maglev" sweep scenes/default.scene --speed 300:500:50 --csv "$tmp/sw.csv" --quiet
check "sweep: one row per run (5) after the header" test "$(grep -vc '^#' "$tmp/sw.csv")" -eq 6
check "sweep: the header carries units (SI, as every column)" grep -q '^run,run.speed \[m/s\],outcome,' "$tmp/sw.csv"
check "sweep: reference speeds inside the range" grep -q '^# reference,span passing = frame heave (v = f L/i),1,' "$tmp/sw.csv"
check "sweep: ride comfort columns" grep -q 'wk_mid \[m/s^2\].*sperling_rear' "$tmp/sw.csv"
for k in 1 2; do
	"$maglev" sweep scenes/default.scene --speed 300:500:50 --shard $k/2 --csv "$tmp/shard$k.csv" --quiet >/dev/null 2>&1
done
check "merge of two shards: exit 0" exit_code 0 "$maglev" merge "$tmp/merged.csv" "$tmp/shard2.csv" "$tmp/shard1.csv"
check "merged shards are the file one machine writes, byte for byte" cmp -s "$tmp/merged.csv" "$tmp/sw.csv"
check "merged shards: the sweep's answer found again from the rows (M-9.9), as one machine writes it" \
	bash -c "grep -q '^# allowed: run.speed ' '$tmp/merged.csv' && ! grep -q '^# allowed:' '$tmp/shard1.csv'"
check "merge with a shard missing: exit 2" exit_code 2 "$maglev" merge "$tmp/m2.csv" "$tmp/shard1.csv"
check "crossed sweep: 2 x 3 runs" exit_code 0 "$maglev" sweep scenes/default.scene --over vehicle.gap=15:30:15 --speed 300:500:100 --csv "$tmp/cross.csv" -q
check "crossed sweep: 6 rows" test "$(grep -vc '^#' "$tmp/cross.csv")" -eq 7
check "empty range: exit 2" exit_code 2 "$maglev" sweep scenes/default.scene --speed 500:300:10
check "empty range: says so" grep -q "is empty" "$tmp/err"
check "absurd range: exit 2" exit_code 2 "$maglev" sweep scenes/default.scene --over run.dt=0.001:1:0.000001
check "unknown sweep key: exit 2" exit_code 2 "$maglev" sweep scenes/default.scene --over vehicle.gpa=1:2:1
check "shard out of range: exit 2" exit_code 2 "$maglev" sweep scenes/default.scene --speed 300:500:50 --shard 3/2
check "a point outside a key's range: exit 2 before any run" exit_code 2 "$maglev" sweep scenes/default.scene --over vehicle.gap=-10:10:10
# one-span runs, so that a slow (sanitizer) build also finishes rows within 2 s,
# and 6001 of them, so that a fast build is still running after 2 s
interrupt INT "[ -n \"\$(find '$tmp' -name 'int.csv.tmp.*')\" ]" $((2 * slow)) \
	"$maglev" sweep scenes/default.scene --set guideway.spans=1 --speed 100:700:0.1 --jobs 2 --csv "$tmp/int.csv"
check "Ctrl-C: exit 130" test $rc -eq 130
check "Ctrl-C: says how far it got" grep -Eq "interrupted: [0-9]+ of 6001 runs finished and written" "$tmp/err"
check "Ctrl-C: finished rows kept, whole" bash -c "test \$(grep -vc '^#' '$tmp/int.csv') -gt 2 && tail -c 1 '$tmp/int.csv' | od -c | grep -q '\\n'"

# int.csv holds the interrupted sweep's rows: replacing them takes --overwrite (test_outputs.sh)
check "sweep of an integer key" exit_code 0 "$maglev" sweep scenes/default.scene --over guideway.spans=1:3:1 --csv "$tmp/int.csv" --overwrite -q
check "sweep of an integer key: 3 rows" test "$(grep -vc '^#' "$tmp/int.csv")" -eq 4
check "the same key swept twice: exit 2" exit_code 2 "$maglev" sweep scenes/default.scene --speed 300:500:100 --over run.speed=1:2:1
"$maglev" sweep scenes/default.scene --speed 300:500:50 --shard 2/2 --set vehicle.gap=20mm --csv "$tmp/other2.csv" --quiet >/dev/null 2>&1
check "merge refuses shards run with other settings" exit_code 2 "$maglev" merge "$tmp/mixed.csv" "$tmp/shard1.csv" "$tmp/other2.csv"
interrupt TERM "[ -n \"\$(find '$tmp' -name 'term_sweep.csv.tmp.*')\" ]" $((2 * slow)) \
	"$maglev" sweep scenes/default.scene --set guideway.spans=1 --speed 100:700:0.1 --jobs 2 --csv "$tmp/term_sweep.csv"
check "SIGTERM of a sweep (a batch system's time limit): exit 130, finished rows kept" bash -c "[ $rc -eq 130 ] && test \$(grep -vc '^#' '$tmp/term_sweep.csv') -gt 2"

# tune
cp scenes/default.scene "$tmp/tune.scene"
check "tune --write: exit 0" exit_code 0 "$maglev" tune "$tmp/tune.scene" --write
check "tune: reports K_cr from the poles and by simulation" bash -c "grep -q '^from poles: *K_cr' '$tmp/out' && grep -q '^by simulation: K_cr' '$tmp/out'"
check "tune --write: gains written into [controller]" grep -Eq '^gap_gain = [0-9.]+ 1/m ; maglev tune' "$tmp/tune.scene"
check "tune --write: the scene's comments kept" grep -q "Fig. 14 is missing" "$tmp/tune.scene"
check "tune --write: the scene still runs" exit_code 0 "$maglev" run "$tmp/tune.scene" -q
check "tune of the paper's law: no crossing, said plainly" bash -c "'$maglev' tune scenes/yau2009-mg1.scene | grep -q 'no classical crossing'"
check "tune --write without gains: exit 2, file untouched" bash -c "cp scenes/yau2009-mg1.scene '$tmp/p.scene'; '$maglev' tune '$tmp/p.scene' --write >/dev/null 2>&1; [ \$? -eq 2 ] && cmp -s scenes/yau2009-mg1.scene '$tmp/p.scene'"

# modes of one 200-span girder: a compact support summary, no "of each" for one
# girder, progress on stderr only when it is a terminal (the eigen-solution takes seconds)
long=(--set guideway.spans=200 --set guideway.continuous=200 --set guideway.modes=2)
check "modes, one 200-span girder: exit 0" exit_code 0 "$maglev" modes scenes/default.scene "${long[@]}"
cp "$tmp/out" "$tmp/long.txt"
cp "$tmp/err" "$tmp/long.err"
check "modes, one 200-span girder: its supports as a run, 'rigid x201'" \
	grep -q "^girder 1 (spans 1-200, 5000 m from x = 0 m; supports rigid x201): 400 modes$" "$tmp/long.txt"
check "modes: no line lists 'rigid' more than once" bash -c "! grep -q 'rigid.*rigid' '$tmp/long.txt'"
check "modes, stderr not a terminal: no progress there" test ! -s "$tmp/long.err"
check "modes, mixed supports: runs of one stiffness, in order" bash -c \
	"'$maglev' modes scenes/default.scene --set guideway.spans=3 --set guideway.continuous=3 --set guideway.modes=2 \
	--set 'guideway.support_stiffness=rigid,100MN/m,100MN/m,rigid' | grep -q '; supports rigid, 100 MN/m x2, rigid): 6 modes'"
check "modes, girders alike: 'of each' stays" bash -c \
	"'$maglev' modes scenes/default.scene --set guideway.continuous=2 | grep -q '^girders 1-6 (spans 1-2 of each, 50 m from x = 0 m; supports rigid x3): 40 modes'"
if command -v script >/dev/null; then
	check "modes, stderr a terminal and over 1 s: progress there, which girder and how long" bash -c \
		"script -qec \"'$maglev' modes scenes/default.scene ${long[*]} >/dev/null\" /dev/null | tr '\r' '\n' | \
		grep -Eq '^maglev modes: girder 1 of 1 \(200 spans, 400 modes\), [0-9]+\.[0-9] s'"
	check "modes, stderr a terminal but quick: no progress" bash -c \
		"[ -z \"\$(script -qec \"'$maglev' modes scenes/default.scene >/dev/null\" /dev/null | tr -d '\r\n ')\" ]"
else
	skip "modes' progress on a terminal (no script(1) to make one)"
fi
# a rigid guideway is said so, not "f1 0 Hz" or "0 modes"; -0 is printed 0
check "run, guideway.modes = 0: 'rigid guideway, no modes'" bash -c \
	"'$maglev' run scenes/default.scene --set guideway.modes=0 --set guideway.spans=2 | \
	grep '^guideway ' | grep -q 'f1 6.481 Hz, rigid guideway, no modes (guideway.modes = 0)$'"
check "run, guideway.modes = 0: no 'f1 0 Hz', no '0 modes'" bash -c \
	"! '$maglev' run scenes/default.scene --set guideway.modes=0 --set guideway.spans=2 | grep -Eq 'f1 0 Hz| 0 modes'"
check "train.car_gap=-0: '0 m apart', the CSV's listing 0 m" bash -c \
	"'$maglev' run scenes/default.scene --set train.cars=2 --set train.car_gap=-0 --set guideway.spans=2 --csv '$tmp/gap.csv' | \
	grep -q '^train      2 cars 0 m apart' && grep -qx '# car_gap = 0 m' '$tmp/gap.csv' && ! grep -q -- '= -0' '$tmp/gap.csv'"
check "check --write of train.car_gap=-0: writes 0 m" bash -c \
	"'$maglev' check scenes/default.scene --set train.car_gap=-0 --write '$tmp/gap.scene' >/dev/null && grep -qx 'car_gap = 0 m' '$tmp/gap.scene'"

# run.acceleration (M-1.2): how the run ended, in the text and the JSON, only when a != 0
check "run: a braking train that stops on the route says so (text, JSON ended.how = stopped)" bash -c \
	"'$maglev' run scenes/default.scene --set run.acceleration=-20 --json '$tmp/brake.json' >'$tmp/brake.txt' && grep -q '^ended      the train stopped at t = 5.5556 s, the front at x = 308.642 m, at 0 km/h' '$tmp/brake.txt' && grep -q '\"ended\": {\"how\": \"stopped\", \"t\": 5.5555555' '$tmp/brake.json'"
check "run: at a = 0 no ended line and no ended key" bash -c \
	"'$maglev' run scenes/default.scene --json '$tmp/const.json' >'$tmp/const.txt' && ! grep -q '^ended' '$tmp/const.txt' && ! grep -q '\"ended\"' '$tmp/const.json'"
check "check: a train that stops before the route is refused on run.acceleration" bash -c \
	"! '$maglev' check scenes/default.scene --set run.approach=100 --set run.speed=50 --set run.acceleration=-13 2>'$tmp/stop.err' && grep -q 'run.acceleration: the train stops after 96.1538 m' '$tmp/stop.err'"

check "sweep with run.acceleration: the reference speeds are those the runs pass through" bash -c \
	"'$maglev' sweep scenes/default.scene --speed 300:320:20 --csv '$tmp/swa0.csv' -q && ! grep -q '^# reference,' '$tmp/swa0.csv' && '$maglev' sweep scenes/default.scene --speed 300:320:20 --set run.acceleration=15 --csv '$tmp/swa1.csv' -q && grep -q '^# reference,span passing = frame heave (v = f L/i),1,4.96484,124.121,446.835,' '$tmp/swa1.csv'"

# maglev scenes: each scene's whole first sentence, wrapped, never cut (issue 25)
mkdir -p "$tmp/data/scenes"
printf '%s\n' '; Sec. 6.1 of a paper: a long first sentence that runs over three lines of' \
	'; the comment, so that the listing has to wrap it, with Eq. 27 and e.g. an' \
	'; abbreviation inside, up to its very end here.  A second sentence not shown.' \
	'' '[run]' >"$tmp/data/scenes/a-very-long-scene-name.scene"
MAGLEV_DATA="$tmp/data" "$maglev" scenes >"$tmp/scenes.txt"
check "scenes: no line wider than 79 columns" awk 'length > 79 { bad = 1 } END { exit bad }' "$tmp/scenes.txt"
check "scenes: the whole first sentence, wrapped under its start, and not the second" bash -c \
	"awk '/a-very-long-scene-name/ { on = 1 } on && (/^  [^ ]/ || !/^ /) && !/a-very-long/ { on = 0 } on' '$tmp/scenes.txt' | sed 's/^  a-very-long-scene-name //; s/^ *//' | tr '\\n' ' ' | grep -qx 'Sec. 6.1 of a paper: a long first sentence that runs over three lines of the comment, so that the listing has to wrap it, with Eq. 27 and e.g. an abbreviation inside, up to its very end here. '"
check "scenes: the default scene's sentence ends with its speed" grep -q '5), at 400 km/h\.$' "$tmp/scenes.txt"

finish
