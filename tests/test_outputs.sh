#!/usr/bin/env bash
# Outputs that are inputs, and outputs over work (README "Outputs that are inputs"): every
# command that writes refuses (exit 2, before it runs) an output that is the scene's rail
# profile (irregularity.file), also through a symlink or a hard link, leaving it as it was;
# run and sweep refuse to write over a scene or a sweep's rows (sweep --csv: unless --resume
# or --overwrite), while run over an earlier run's CSV or JSON is allowed; sweep --json that
# cannot be written is found before any run; Ctrl-C of a sweep without --csv says that nothing
# was kept, on a line of its own after the progress bar; "1 thread", not "1 threads".
# usage: test_outputs.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3

cat >"$tmp/f.scene" <<'SCENE'
[irregularity]
profile = file
file = rail.csv
SCENE
awk 'BEGIN { printf "x [m],r [mm]\n"; for (i = 0; i <= 4010; i++) { x = -1 + i * 0.1;
	printf "%.6f,%.6f\n", x, 0.5 * sin(6.283185307 * x / 20) } }' >"$tmp/rail.csv"
cp "$tmp/rail.csv" "$tmp/rail.orig"
ln -s rail.csv "$tmp/soft.csv"
ln "$tmp/rail.csv" "$tmp/hard.csv"

# ---- 1. the rail profile is an input of every command that writes ----
rail_refused() { # DESCRIPTION COMMAND...: exit 2, says it is the rail, the rail unchanged
	check "$1: exit 2" exit_code 2 "${@:2}"
	check_showing "$1: says it is the rail profile being read" "$tmp/err" \
		said "that is the rail profile (irregularity.file) being read"
	check "$1: the rail is as it was" cmp -s "$tmp/rail.csv" "$tmp/rail.orig"
}
rail_refused "run --csv RAIL" "$maglev" run "$tmp/f.scene" --csv "$tmp/rail.csv" -q
rail_refused "run --json RAIL" "$maglev" run "$tmp/f.scene" --json "$tmp/rail.csv" -q
rail_refused "run --seeds --csv RAIL" "$maglev" run "$tmp/f.scene" --seeds 2 --csv "$tmp/rail.csv" -q
rail_refused "run --csv a symlink to the rail" "$maglev" run "$tmp/f.scene" --csv "$tmp/soft.csv" -q
rail_refused "run --json a hard link to the rail" "$maglev" run "$tmp/f.scene" --json "$tmp/hard.csv" -q
rail_refused "sweep --csv RAIL" "$maglev" sweep "$tmp/f.scene" --speed 100:200:100 --csv "$tmp/rail.csv" -q
rail_refused "sweep --json RAIL" "$maglev" sweep "$tmp/f.scene" --speed 100:200:100 --json "$tmp/rail.csv" -q
rail_refused "sweep --csv RAIL --overwrite" "$maglev" sweep "$tmp/f.scene" --speed 100:200:100 --csv "$tmp/rail.csv" --overwrite -q
rail_refused "bode --csv RAIL" "$maglev" bode "$tmp/f.scene" --csv "$tmp/rail.csv"
rail_refused "modes --csv RAIL" "$maglev" modes "$tmp/f.scene" --csv "$tmp/rail.csv"
rail_refused "check --write RAIL" "$maglev" check "$tmp/f.scene" --write "$tmp/rail.csv"
if "$maglev" render 2>&1 | grep -q "this build has no renderer"; then
	skip "render --video RAIL (this build has no renderer)"
else
	rail_refused "render --video RAIL --overwrite" "$maglev" render "$tmp/f.scene" --video "$tmp/rail.csv" --overwrite
fi
check "the rail still runs" exit_code 0 "$maglev" run "$tmp/f.scene" --set run.dt=0.5ms -q

# ---- 2. a scene or a sweep's rows are not overwritten ----
cp scenes/default.scene "$tmp/my.scene"
echo "; edited" >>"$tmp/my.scene"
cp "$tmp/my.scene" "$tmp/my.orig"
cp "$tmp/my.scene" "$tmp/noext"
check_refused "run --csv over a scene" 2 "my.scene holds a scene; choose another file" \
	"$maglev" run default --csv "$tmp/my.scene" -q
check "run --csv over a scene: the scene is as it was" cmp -s "$tmp/my.scene" "$tmp/my.orig"
check_refused "run --json over a scene without .scene (its first line is a [section])" 2 \
	"noext holds a scene" "$maglev" run default --json "$tmp/noext" -q
check "run --json over a scene: the scene is as it was" cmp -s "$tmp/noext" "$tmp/my.orig"
check_refused "sweep --csv over a scene, even with --overwrite" 2 "my.scene holds a scene" \
	"$maglev" sweep default --speed 100:200:100 --csv "$tmp/my.scene" --overwrite -q
check "sweep over a scene: the scene is as it was" cmp -s "$tmp/my.scene" "$tmp/my.orig"

"$maglev" sweep default --speed 100:400:100 --csv "$tmp/partial.csv" -q
cp "$tmp/partial.csv" "$tmp/partial.orig"
check_refused "sweep --csv over a sweep without --resume or --overwrite" 2 \
	"--csv .*partial.csv holds 4 rows of a sweep: --resume continues it, --overwrite replaces it" \
	"$maglev" sweep default --speed 100:700:100 --csv "$tmp/partial.csv" -q
check "refused before any run: nothing on stdout" test ! -s "$tmp/out"
check "refused: the sweep's rows are as they were" cmp -s "$tmp/partial.csv" "$tmp/partial.orig"
check_refused "run --csv over a sweep's rows" 2 "partial.csv holds 4 rows of a sweep: choose another file" \
	"$maglev" run default --csv "$tmp/partial.csv" -q
check_refused "sweep --json over a sweep's rows" 2 "partial.csv holds 4 rows of a sweep" \
	"$maglev" sweep default --speed 100:200:100 --json "$tmp/partial.csv" -q
check_refused "--resume and --overwrite together" 2 "give one" \
	"$maglev" sweep default --speed 100:700:100 --csv "$tmp/partial.csv" --resume --overwrite -q
check "sweep --overwrite replaces the sweep" exit_code 0 \
	"$maglev" sweep default --speed 100:700:100 --csv "$tmp/partial.csv" --overwrite -q
check "sweep --overwrite: 7 rows now" test "$(grep -c '^[0-9]' "$tmp/partial.csv")" -eq 7
cp "$tmp/partial.orig" "$tmp/partial.csv"
"$maglev" sweep default --speed 100:400:100 --csv "$tmp/long.csv" -q
check "sweep --resume continues a sweep" exit_code 0 \
	"$maglev" sweep default --speed 100:400:100 --csv "$tmp/partial.csv" --resume
check_showing "sweep --resume: its 4 rows kept" "$tmp/err" said "4 rows kept from"
check "a run over an earlier run's CSV and JSON is allowed" exit_code 0 \
	"$maglev" run default --csv "$tmp/run.csv" --json "$tmp/run.json" -q
check "... and again (a rerun)" exit_code 0 "$maglev" run default --csv "$tmp/run.csv" --json "$tmp/run.json" -q

# ---- 4. sweep --json that cannot be written: found before any run ----
check_refused "sweep --json in a missing folder: exit 1" 1 "nowhere/a.json: cannot write" \
	"$maglev" sweep default --speed 100:700:100 --json "$tmp/nowhere/a.json"
check "... before any run: no row on stdout" test ! -s "$tmp/out"
check "a probe leaves nothing beside the JSON" exit_code 0 \
	"$maglev" sweep default --speed 100:200:100 --json "$tmp/probe.json" -q
check "... but the JSON (no temporary file left)" test "$(ls "$tmp" | grep -c 'probe.json')" -eq 1

# ---- 3. Ctrl-C of a sweep without --csv: nothing was kept ----
interrupt INT "[ -s '$tmp/out' ]" $((1 * slow)) \
	"$maglev" sweep default --set guideway.spans=1 --speed 100:700:0.1 --jobs 2
check "Ctrl-C, rows to a pipe: exit 130" test "$rc" -eq 130
check_showing "Ctrl-C, rows to a pipe: says nothing was kept and what keeps rows" "$tmp/err" \
	grep -Eq "interrupted: [0-9]+ of 6001 runs written to standard output; nothing was kept: give --csv FILE to keep rows, then --resume continues" "$tmp/err"
if ! command -v script >/dev/null 2>&1 || ! script -qec true /dev/null >/dev/null 2>&1; then
	skip "Ctrl-C of a terminal sweep (script(1) cannot give a pseudo-terminal here)"
else
	script -qec "timeout --foreground -s INT $((3 * slow)) '$maglev' sweep default --set guideway.spans=1 --speed 100:700:0.1 --jobs 2" \
		/dev/null </dev/null >"$tmp/tty.raw" 2>&1
	# the terminal as it shows the bytes: '\r' back to column 0, text over what was there
	"$py" - "$tmp/tty.raw" >"$tmp/tty" <<'PY'
import sys
for raw in open(sys.argv[1], encoding="utf-8", errors="replace").read().split("\n"):
    line = []
    for k, seg in enumerate(raw.split("\r")):
        line[:len(seg)] = list(seg)
    print("".join(line).rstrip())
PY
	check_showing "Ctrl-C of a terminal sweep: shown, nothing kept, on a line of its own" "$tmp/tty" \
		grep -Eq "^maglev sweep: interrupted: [0-9]+ of 6001 runs shown; nothing was kept: give --csv FILE to keep rows, then --resume continues$" "$tmp/tty"
	check_showing "Ctrl-C of a terminal sweep: nothing written after the bar on its line" "$tmp/tty" \
		bash -c "! grep -E 'runs, .* s left .' '$tmp/tty'"
fi

# ---- 5. small ones ----
check_refused "--over a misspelt key: did you mean, as --set says" 2 \
	"vehicle.gpa: unknown key, did you mean 'vehicle.gap'?" "$maglev" sweep default --over vehicle.gpa=1:2:1
check_refused "--speed with a zero step: the step must be > 0" 2 "run.speed: STEP must be > 0 (got 100:700:0)" \
	"$maglev" sweep default --speed 100:700:0
check "a descending range is still taken" exit_code 0 "$maglev" sweep default --speed 300:200:-100 --csv "$tmp/down.csv" -q
check_refused "criteria.gap_min in mm: a share of vehicle.gap" 2 \
	"criteria.gap_min: is a share of vehicle.gap: a plain number or a percentage, e.g. 0.5 or 50 % (got '7.5mm')" \
	"$maglev" run default --set criteria.gap_min=7.5mm -q
check "run --seeds --strict, gap_min failing: exit 6" exit_code 6 \
	"$maglev" run default --seeds 4 --strict -q --set criteria.gap_min=0.9
check_showing "run --seeds --strict: no trailing comma (an ensemble has no where)" "$tmp/err" \
	grep -Eqx "maglev run: --strict: gap_min failed, [0-9]+\.[0-9] % of its limit" "$tmp/err"
check "run --strict, one rail: exit 6" exit_code 6 "$maglev" run default --strict -q --set criteria.gap_min=0.9
check_showing "run --strict, one rail: its car" "$tmp/err" \
	grep -Eqx "maglev run: --strict: gap_min failed, [0-9]+\.[0-9] % of its limit, car 1" "$tmp/err"
if command -v script >/dev/null 2>&1 && script -qec true /dev/null >/dev/null 2>&1; then
	script -qec "'$maglev' sweep default --speed 300:400:100 --over guideway.span_length=20:25:5 -q" \
		/dev/null </dev/null | tr -d '\r' >"$tmp/table"
	check_showing "a two-key table: a long key cut with a '.', not mid-word" "$tmp/table" \
		grep -Eq "^ +speed span_len\. outcome" "$tmp/table"
	check_showing "a two-key table: the first line names the key whole" "$tmp/table" \
		grep -q "over run.speed x guideway.span_length" "$tmp/table"
	check_showing "a two-key table: 80 columns" "$tmp/table" bash -c "! tail -n +2 '$tmp/table' | grep -q '.\{81\}'"
else
	skip "a two-key table's header (script(1) cannot give a pseudo-terminal here)"
fi
check "sweep --jobs 1" exit_code 0 "$maglev" sweep default --speed 100:200:100 --jobs 1 --csv "$tmp/one.csv"
check_showing "on 1 thread, not 1 threads" "$tmp/err" grep -q "on 1 thread$" "$tmp/err"
finish
