#!/usr/bin/env bash
# irregularity.profile = file (docs/model.md M-4.6) in the faces: a good profile passes
# `maglev check` (which says what it read and what the run reads), the run CSV's scene listing
# names it with its checksum, and bad files are refused with exit 2, "FILE:LINE: what" and then
# "SCENE:LINE: irregularity.file: ...": unsorted, NaN, too coarse, too short, no header, wrong
# units, /dev/zero, NUL bytes, a FIFO, a directory, a missing file, profile = file without a file.
# usage: test_rail_file_cli.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"

cat >"$tmp/f.scene" <<'SCENE'
[irregularity]
profile = file
file = rail.csv
SCENE
# a level-ish rail at h = 0.1 m from -1 to 400 m (the default run reads to 338.5 m)
profile() { # STEP FROM TO: x,r rows of r = 0.5 mm sin(2 pi x / 20 m)
	awk -v h="$1" -v a="$2" -v b="$3" 'BEGIN { printf "x [m],r [mm]\n";
		for (i = 0; a + i * h <= b + 1e-9; i++) { x = a + i * h; printf "%.6f,%.6f\n", x, 0.5 * sin(6.283185307 * x / 20) } }'
}
profile 0.1 -1 400 >"$tmp/rail.csv"
check "a good profile: maglev check exit 0" exit_code 0 "$maglev" check "$tmp/f.scene"
check_showing "check says what it read (4011 samples, the checksum)" "$tmp/out" \
	grep -Eq "irregularity.file: .*rail.csv: 4011 samples, x = -1 to 400 m, spacing <= 0.1 m .*fnv1a64 [0-9a-f]{16}" "$tmp/out"
check_showing "check says what the run reads and that a shorter file is refused" "$tmp/out" \
	grep -q "the run reads it from x = 0 to 338.5 m (cubic Hermite, tapered over 5 m); a file that ends before that is refused" "$tmp/out"
sum=$(grep -o 'fnv1a64 [0-9a-f]*' "$tmp/out")
check "a run on it completes" exit_code 0 "$maglev" run "$tmp/f.scene" --csv "$tmp/run.csv" --set run.dt=0.5ms
check_showing "the run's text names the file, its checksum and what it reads" "$tmp/out" \
	grep -q "^rail       file .*rail.csv: 4011 samples, x = -1 to 400 m, $sum; read from 0 to 338.5 m by cubic Hermite, tapered over 5 m" "$tmp/out"
check_showing "the run CSV's listing names the file and its checksum" "$tmp/run.csv" \
	grep -q "^# file = rail.csv ; read as .*rail.csv: 4011 samples, x = -1 to 400 m, $sum" "$tmp/run.csv"

bad_file() { # DESCRIPTION PATTERN: rail.csv (already written) refused at the scene's line 3
	check "$1: exit 2" exit_code 2 "$maglev" check "$tmp/f.scene"
	check_showing "$1: $2" "$tmp/err" grep -Eq -- "$2" "$tmp/err"
	check_showing "$1: and at the scene's line" "$tmp/err" \
		grep -q "f.scene:3: irregularity.file: rail.csv: refused" "$tmp/err"
}
{ profile 0.1 -1 400 | head -50; echo "3.0,0.1"; profile 0.1 5 400 | tail -n +2; } >"$tmp/rail.csv"
bad_file "unsorted" "rail.csv:51: x = 3 m is not after the previous x = 3.8 m \(x must rise\)"
{ profile 0.1 -1 400 | head -20; echo "2,nan"; } >"$tmp/rail.csv"
bad_file "NaN" "rail.csv:21: x and r must be finite numbers \(got '2,nan'\)"
{ profile 0.1 -1 400 | head -20; echo "2,1e999"; } >"$tmp/rail.csv"
bad_file "overflow" "rail.csv:21: x and r must be finite numbers"
# found by tests/fuzz/fuzz_rail.c: a blank x was read as 0, a hexadecimal one taken, and a
# secant that overflows made the rail NaN (the fuzz regressions replay them too)
{ profile 0.1 -1 400 | head -20; echo " ,0.1"; } >"$tmp/rail.csv"
bad_file "blank x" "rail.csv:21: x and r must be finite numbers \(got ' ,0.1'\)"
{ profile 0.1 -1 400 | head -20; echo "0x10,0.1"; } >"$tmp/rail.csv"
bad_file "hexadecimal x" "rail.csv:21: x and r must be finite numbers \(got '0x10,0.1'\)"
{ profile 0.1 -1 400 | head -20; echo "0.95,2000"; profile 0.1 1 400 | tail -n +2; } >"$tmp/rail.csv"
bad_file "steeper than 1" "rail.csv:21: r changes by 1.9998[0-9]* m over 0.15 m from x = 0.8 m: a slope above 1 is no rail irregularity \(M-4.6\)"
profile 0.1 -1 400 | tail -n +2 >"$tmp/rail.csv"
bad_file "no header" "rail.csv:1: header must be 'x \[m\],r \[mm\]'"
{ echo "x [m],r [s]"; profile 0.1 -1 400 | tail -n +2; } >"$tmp/rail.csv"
bad_file "wrong units" "rail.csv:1: r \[s\]: not a length unit"
: >"$tmp/rail.csv"
bad_file "empty" "rail.csv: empty: no header"
# a spreadsheet's UTF-8 byte order mark before the header is no part of it
{ printf '\xef\xbb\xbf'; profile 0.1 -1 400; } >"$tmp/rail.csv"
check "a UTF-8 BOM before the header: accepted (exit 0)" exit_code 0 "$maglev" check "$tmp/f.scene"
check_showing "a UTF-8 BOM: its 4011 samples read" "$tmp/out" grep -q "rail.csv: 4011 samples" "$tmp/out"
{ printf '\xef\xbb'; profile 0.1 -1 400; } >"$tmp/rail.csv"
bad_file "a BOM cut short" "rail.csv:1: header must be 'x \\[m\\],r \\[mm\\]'"

# spacing and extent: the core's check, at the scene's line with the file's line
profile 0.2 -1 400 >"$tmp/rail.csv"
check "too coarse (0.2 m > 1 m / 8): exit 2" exit_code 2 "$maglev" check "$tmp/f.scene"
check_showing "too coarse: the scene's line, the file's line, the limit" "$tmp/err" \
	grep -q "f.scene:3: irregularity.file: .*rail.csv:3: spacing 0.2 m (x = -1 to -0.8 m) is coarser than irregularity.wavelength_min / 8 = 0.125 m (M-4.6)" "$tmp/err"
check "too coarse passes with a longer wavelength_min (2 m: limit 0.25 m)" \
	exit_code 0 "$maglev" check "$tmp/f.scene" --set irregularity.wavelength_min=2
profile 0.1 -1 300 >"$tmp/rail.csv"
check "too short (ends at 300 m): exit 2" exit_code 2 "$maglev" check "$tmp/f.scene"
check_showing "too short: what it covers and what the run reads" "$tmp/err" \
	grep -q "f.scene:3: irregularity.file: .*rail.csv: covers x = -1 to 300 m; the run reads the rail from 0 to 338.5 m" "$tmp/err"
check "too short: run refuses it too, nothing ran" exit_code 2 "$maglev" run "$tmp/f.scene"

# not files of samples at all
check_refused "/dev/zero" 2 "^/dev/zero: not a regular file (a device or FIFO), not a profile CSV" \
	"$maglev" check "$tmp/f.scene" --set irregularity.file=/dev/zero
check_showing "/dev/zero: and at --set" "$tmp/err" grep -q "^--set: irregularity.file: /dev/zero: refused" "$tmp/err"
head -c 4096 /dev/zero >"$tmp/zeros.csv"
check_refused "a file of NUL bytes" 2 "zeros.csv:1: NUL byte: not a text CSV" \
	"$maglev" check "$tmp/f.scene" --set "irregularity.file=$tmp/zeros.csv"
mkfifo "$tmp/fifo" 2>/dev/null &&
	check_refused "a FIFO (refused before opening: no block)" 2 "fifo: not a regular file" \
		timeout 10 "$maglev" check "$tmp/f.scene" --set "irregularity.file=$tmp/fifo"
check_refused "a directory" 2 "a directory, not a profile CSV" \
	"$maglev" check "$tmp/f.scene" --set "irregularity.file=$tmp"
check_refused "a missing file" 2 "nothere.csv: cannot open: No such file or directory" \
	"$maglev" check "$tmp/f.scene" --set "irregularity.file=$tmp/nothere.csv"
printf '[irregularity]\nprofile = file\n' >"$tmp/nofile.scene"
check_refused "profile = file without a file" 2 \
	"irregularity.file: profile = file needs irregularity.file = PATH" "$maglev" check "$tmp/nofile.scene"
# the explorer shows the path and reads a new one against the scene's folder before taking it
profile 0.1 -1 400 >"$tmp/rail.csv"
cp "$tmp/rail.csv" "$tmp/rail2.csv"
tui_edit() { # NAME VALUE: edit irregularity.file to VALUE by a key script, the screen in NAME.txt
	printf 'wait\nkey /\ntype irregularity.file\nkey Enter Enter\ntype %s\nkey Enter\n' "$2" >"$tmp/$1.keys"
	mkdir -p "$tmp/elsewhere"
	(cd "$tmp/elsewhere" && timeout 60 "$maglev_abs" tui "$tmp/f.scene" --script "$tmp/$1.keys" --dump "$tmp/$1.txt")
}
maglev_abs=$(realpath "$maglev")
if "$maglev" tui --help 2>&1 | grep -q -- "--script"; then
	check_showing "explorer: the key script runs" "$tmp/err" tui_edit tui_ok rail2.csv 2>"$tmp/err"
	check_showing "explorer: the edit to another file is taken (its folder is the scene's)" \
		"$tmp/tui_ok.txt" grep -q "irregularity.file = rail2.csv (was rail.csv)" "$tmp/tui_ok.txt"
	tui_edit tui_bad nothere.csv 2>"$tmp/err"
	# (a message wider than the screen wraps onto the line above: the reason may be on the next line)
	check_showing "explorer: a missing file is refused in place with the reason" "$tmp/tui_bad.txt" \
		grep -q "irregularity.file = nothere.csv refused (still rail.csv):" "$tmp/tui_bad.txt"
else
	skip "explorer: editing irregularity.file (no explorer in this build)"
fi
finish
