#!/usr/bin/env bash
# Defects an attacker found, one check (or a few) per defect found,
# each failing on the code before the fix: unbounded reads, temporary files
# left by a second Ctrl-C, shards taken on trust, tune --write breaking a
# scene, invalid JSON and CSV, a render folder of older frames, empty
# figures that succeed, and the messages that misled.  The explorer's own
# cases are in tests/test_tui_faults.sh.
# usage: tests/test_attack.sh path/to/maglev
set -u
maglev=$(realpath "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
on_fail() { echo "--- stderr:"; head -c 1500 "$tmp/err"; }
scene=scenes/default.scene
short=(--set guideway.spans=2 --set settlement.profile=none)
py=
for c in python3 /usr/bin/python3; do
	if command -v "$c" >/dev/null && "$c" -c 'import json, csv' 2>/dev/null; then py=$c; break; fi
done
have_render=false
"$maglev" help plot >/dev/null 2>&1 && "$maglev" plot 2>&1 | grep -q "which CSV" && have_render=true

# ---- 1. unbounded reads: refused in well under the time limit, memory untouched
if $have_render; then
	check "plot /dev/zero: refused at once (NUL byte), exit 2, no figure" bash -c \
		"timeout 20 '$maglev' plot /dev/zero --out '$tmp/z.png' 2>'$tmp/err'; [ \$? -eq 2 ] && grep -q 'NUL byte' '$tmp/err' && [ ! -e '$tmp/z.png' ]"
	check "plot of a folder: says it is a folder" bash -c \
		"! '$maglev' plot '$tmp' --out '$tmp/z.png' 2>'$tmp/err' && grep -q 'is a folder' '$tmp/err'"
	head -c 2000000 /dev/zero | tr '\0' 'x' >"$tmp/oneline.csv"
	check "plot of a 2 MB line: refused (lines are at most 1 MiB)" bash -c \
		"! '$maglev' plot '$tmp/oneline.csv' --out '$tmp/z.png' 2>'$tmp/err' && grep -q 'longer than 1048576 bytes' '$tmp/err'"
fi
check "merge m.csv /dev/zero: refused at once, exit 2, nothing written" bash -c \
	"timeout 20 '$maglev' merge '$tmp/m.csv' /dev/zero 2>'$tmp/err'; [ \$? -eq 2 ] && [ ! -e '$tmp/m.csv' ]"

# ---- 7. a second Ctrl-C leaves no temporary file; a sweep keeps whole rows
# (the first signal during a long rail synthesis, the second 0.3 s later)
big=(--set irregularity.waves=100000 --set irregularity.wavelength_min=0.02m --set run.dt=0.02ms)
mkdir -p "$tmp/twice"
"$maglev" run "$scene" "${big[@]}" --csv "$tmp/twice/r.csv" --json "$tmp/twice/r.json" -q 2>/dev/null &
pid=$!
wait_for "[ -n \"\$(ls '$tmp/twice')\" ]" 10
kill -INT $pid 2>/dev/null; sleep 0.3; kill -INT $pid 2>/dev/null
wait $pid
check "run, two Ctrl-C: no temporary file, no output" bash -c "[ -z \"\$(ls '$tmp/twice')\" ]"
mkdir -p "$tmp/sw2"
"$maglev" sweep "$scene" --speed 100:700:1 --jobs 1 --csv "$tmp/sw2/s.csv" -q 2>/dev/null &
pid=$!
# once two rows are in its (temporary) file, however loaded the machine
wait_for "[ \$(cat '$tmp/sw2/'* 2>/dev/null | grep -c '^[0-9]') -ge 2 ]" 60
kill -INT $pid 2>/dev/null; sleep 0.02; kill -INT $pid 2>/dev/null
wait $pid
check "sweep, two Ctrl-C: its finished rows kept, whole, no temporary file" bash -c \
	"[ \"\$(ls '$tmp/sw2')\" = s.csv ] && [ \$(grep -c '^[0-9]' '$tmp/sw2/s.csv') -ge 1 ] && \
	[ \"\$(awk -F, '!/^#/ { print NF }' '$tmp/sw2/s.csv' | sort -u | wc -l)\" -eq 1 ]"

# ---- 8. merge takes nothing on trust
"$maglev" sweep "$scene" "${short[@]}" --speed 300:500:50 --csv "$tmp/one.csv" -q
"$maglev" sweep "$scene" "${short[@]}" --speed 300:500:50 --shard 1/2 --csv "$tmp/s1.csv" -q
cp "$scene" "$tmp/copy.scene"
(cd "$tmp" && "$maglev" sweep ./copy.scene "${short[@]}" --speed 300:500:50 --shard 2/2 --csv s2.csv -q)
check "merge: the same scene by another path is the same sweep, byte for byte" bash -c \
	"'$maglev' merge '$tmp/m.csv' '$tmp/s1.csv' '$tmp/s2.csv' && cmp -s '$tmp/m.csv' '$tmp/one.csv'"
check "merge: a shard given twice: refused" bash -c \
	"! '$maglev' merge '$tmp/m2.csv' '$tmp/s1.csv' '$tmp/s1.csv' '$tmp/s2.csv' 2>'$tmp/err' && grep -q 'given twice' '$tmp/err' && [ ! -e '$tmp/m2.csv' ]"
check "merge: the output is one of the shards: refused, the shard whole" bash -c \
	"cp '$tmp/s1.csv' '$tmp/keep.csv'; ! '$maglev' merge '$tmp/s1.csv' '$tmp/s1.csv' '$tmp/s2.csv' 2>/dev/null && cmp -s '$tmp/s1.csv' '$tmp/keep.csv'"
edit() { sed "$1" "$tmp/s1.csv" >"$tmp/e.csv"; ! cmp -s "$tmp/e.csv" "$tmp/s1.csv"; }
for e in 's/^0,83.3333333333333,/0,86.1111111111111,/' '3s/completed/contact/' '3s/,[0-9.]*,/,abc,/3' '3s/,[0-9.]*,/,nan,/5'; do
	check "merge: an edited shard ($e): refused" bash -c \
		"edit() { sed \"\$1\" '$tmp/s1.csv' >'$tmp/e.csv'; ! cmp -s '$tmp/e.csv' '$tmp/s1.csv'; }; edit '$e' && ! '$maglev' merge '$tmp/m3.csv' '$tmp/e.csv' '$tmp/s2.csv' 2>'$tmp/err' && [ ! -e '$tmp/m3.csv' ]"
done
check "merge: a '#' line saying shard=2/2 on 1/2's rows: refused" bash -c \
	"sed 's/shard=1\/2/shard=2\/2/' '$tmp/s1.csv' >'$tmp/e.csv' && ! '$maglev' merge '$tmp/m4.csv' '$tmp/e.csv' '$tmp/s2.csv' 2>'$tmp/err' && grep -q 'does not belong to shard 2/2' '$tmp/err'"
sed -i 's/^ei = .*/ei = 2.6e7 kN*m^2/' "$tmp/copy.scene"
(cd "$tmp" && "$maglev" sweep ./copy.scene "${short[@]}" --speed 300:500:50 --shard 2/2 --csv s2b.csv -q)
check "merge: a scene edited between shards (ei): another sweep, refused" bash -c \
	"! '$maglev' merge '$tmp/m5.csv' '$tmp/s1.csv' '$tmp/s2b.csv' 2>'$tmp/err' && grep -q 'another scene, overrides or axes' '$tmp/err'"
sed '/^# maglev sweep end/,$d' "$tmp/s2.csv" | head -c -20 >"$tmp/cut.csv" # the last row cut mid-way
check "merge: a row cut short says so (not '66 fields of 66')" bash -c \
	"! '$maglev' merge '$tmp/m6.csv' '$tmp/s1.csv' '$tmp/cut.csv' 2>'$tmp/err' && grep -q 'cut short (no end of line)' '$tmp/err'"

# ---- 9. tune --write: a repeated [controller] stays valid, CRLF stays CRLF
printf '[controller]\nlaw = flux-gap\n[vehicle]\ngap = 15 mm\n[controller]\ngap_gain = auto\n' >"$tmp/two.scene"
check "tune --write into a scene with two [controller]: the result reads" bash -c \
	"'$maglev' tune '$tmp/two.scene' --method poles --write >/dev/null && '$maglev' check '$tmp/two.scene' >/dev/null && [ \$(grep -c '^gap_gain' '$tmp/two.scene') -eq 1 ]"
printf '[vehicle]\r\ngap = 15 mm\r\n' >"$tmp/crlf.scene"
check "tune --write keeps CRLF line ends" bash -c \
	"'$maglev' tune '$tmp/crlf.scene' --method poles --write >/dev/null && [ \$(grep -c \$'\\r\$' '$tmp/crlf.scene') -eq \$(wc -l <'$tmp/crlf.scene') ]"

# ---- 10. JSON and CSV valid whatever the path or the numbers
if [ -n "$py" ]; then
	strict="import json,sys
def no(x): raise ValueError('not JSON: ' + x)
json.load(open(sys.argv[1]), parse_constant=no)"
	qpath="$tmp/q\"uote\\back.scene"
	cp "$scene" "$qpath"
	"$maglev" run "$qpath" "${short[@]}" --json "$tmp/q.json" -q
	check "JSON of a scene named q\"uote\\back: strict RFC 8259 parse" "$py" -c "$strict" "$tmp/q.json"
	"$maglev" run "$scene" "${short[@]}" --set vehicle.current=1e-300 --json "$tmp/nan.json" -q 2>/dev/null
	check "JSON of a run that became non-finite: strict parse, null and nonfinite said" bash -c \
		"'$py' -c \"\$0\" '$tmp/nan.json' && grep -q '\"nonfinite\": true' '$tmp/nan.json' && grep -q null '$tmp/nan.json'" "$strict"
else
	echo "SKIP: strict JSON checks (no python3)"
fi
nl_dir="$tmp/new
line"
mkdir -p "$nl_dir" && cp "$scene" "$nl_dir/s.scene"
"$maglev" sweep "$nl_dir/s.scene" "${short[@]}" --speed 300:400:100 --csv "$tmp/nl.csv" -q
check "sweep of a scene whose path holds a newline: every line a header, a row or a '#' line" bash -c \
	"[ \$(grep -cv '^run,\\|^[0-9]\\|^#' '$tmp/nl.csv') -eq 0 ] && '$maglev' merge '$tmp/nlm.csv' '$tmp/nl.csv'"

# ---- 11. render into a folder of older frames
if $have_render; then
	mkdir -p "$tmp/fr"
	"$maglev" render "$scene" --out "$tmp/fr" --size 64x36 --frames 0:9 >/dev/null 2>&1
	check "render into a folder of an earlier render's frames: refused, exit 2, frames kept" bash -c \
		"'$maglev' render '$scene' --out '$tmp/fr' --size 160x90 --frames 0:2 >/dev/null 2>'$tmp/err'; [ \$? -eq 2 ] && grep -q 'holds 10 frame_' '$tmp/err' && [ \$(ls '$tmp/fr' | wc -l) -eq 10 ]"
	check "render --overwrite: the earlier frames removed first, only the new ones there" bash -c \
		"'$maglev' render '$scene' --out '$tmp/fr' --size 160x90 --frames 0:2 --overwrite >/dev/null 2>&1 && [ \$(ls '$tmp/fr' | wc -l) -eq 3 ]"
fi

# ---- 12. plot never succeeds with an empty figure
if $have_render; then
	printf 't [s],a [m/s^2],b [m/s^2]\n0,nan,1e308\n1,nan,-1e308\n2,abc,\n' >"$tmp/bad.csv"
	check "plot of an all-NaN column: refused, says why" bash -c \
		"! '$maglev' plot '$tmp/bad.csv' --y a --out '$tmp/b.png' 2>'$tmp/err' && grep -q 'no number to draw' '$tmp/err' && [ ! -e '$tmp/b.png' ]"
	check "plot of +-1e308 values: refused (beyond any axis)" bash -c \
		"! '$maglev' plot '$tmp/bad.csv' --y b --out '$tmp/b.png' 2>/dev/null && [ ! -e '$tmp/b.png' ]"
	printf 't [s],a [m/s^2]\n0,1\n1,abc\n2,3\n' >"$tmp/some.csv"
	check "plot with a cell that is not a number: drawn, and says how many were left out" bash -c \
		"'$maglev' plot '$tmp/some.csv' --y a --out '$tmp/s.png' 2>'$tmp/err' && grep -q '1 of 3 cells' '$tmp/err'"
	check "plot --y '': refused" bash -c "! '$maglev' plot '$tmp/some.csv' --y '' --out '$tmp/e.png' 2>/dev/null"
	check "plot --size with --dpi: refused (was: dpi won silently)" bash -c \
		"! '$maglev' plot '$tmp/some.csv' --size 320x200 --dpi 100 --out '$tmp/e.png' 2>/dev/null"
fi

# ---- messages that misled
check "1e-320 for a gap: the key's range, not a double's" bash -c \
	"! '$maglev' run '$scene' --set vehicle.gap=1e-320 2>'$tmp/err' && grep -qF 'vehicle.gap takes (0 mm, 200 mm]' '$tmp/err'"
check "1e308 km/h: the key's range" bash -c \
	"! '$maglev' run '$scene' --set 'run.speed=1e308 km/h' 2>'$tmp/err' && grep -qF 'must be <= 1080 km/h' '$tmp/err'"
check "a no-break space before the unit reads as a space" \
	"$maglev" run "$scene" "${short[@]}" --set "vehicle.gap=20 mm" -q
check "--csv without a file: says it needs one" bash -c \
	"! '$maglev' run '$scene' --csv 2>'$tmp/err' && grep -qF -- '--csv needs a file name' '$tmp/err'"
check "--speed 100:400:50:5: the bad unit said once" bash -c \
	"! '$maglev' sweep '$scene' --speed 100:400:50:5 2>'$tmp/err' && [ \$(wc -l <'$tmp/err') -eq 1 ]"
check "run.t_end=4e4 over the memory limit: names run.t_end" bash -c \
	"! '$maglev' run '$scene' --set run.t_end=4e4 --set run.dt=10ms 2>'$tmp/err' && grep -q '^--set: run.t_end: the run would need' '$tmp/err'"
mkdir -p "$tmp/dir" && cp "$scene" "$tmp/dir.scene"
check "check DIR beside DIR.scene: reads DIR.scene" bash -c "cd '$tmp' && '$maglev' check dir | grep -q 'dir.scene: ok'"
check "--json -: the JSON on standard output, no file named -" bash -c \
	"cd '$tmp' && '$maglev' run '$PWD/$scene' ${short[*]} --json - | grep -q '\"result\"' && [ ! -e '$tmp/-' ]"
check "settlement.supports with profile bowl: noted, with the wrong count" bash -c \
	"'$maglev' run '$scene' ${short[*]} --set settlement.profile=bowl --set 'settlement.supports=0mm,1mm' -q 2>'$tmp/err'; grep -q 'supports: note: its 2 values are not used' '$tmp/err'"
check "--every without --csv: refused" bash -c "! '$maglev' run '$scene' --every 10 2>/dev/null"
check "a second --csv: refused (was: the second won)" bash -c "! '$maglev' run '$scene' --csv a.csv --csv b.csv 2>/dev/null"
"$maglev" sweep "$scene" --speed 100:700:0.01 >/dev/null 2>"$tmp/long.err" &
pid=$!
wait_for "grep -q '60001 runs, about' '$tmp/long.err'" 30
kill -INT $pid 2>/dev/null
wait $pid
check "a sweep of 60,001 runs says how long before it starts" grep -q '60001 runs, about' "$tmp/long.err"
finish
