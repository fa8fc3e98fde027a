#!/usr/bin/env bash
# M-4.5 in every face: a bump the step cannot resolve is refused at its line with the dt it
# needs (run, check), a sweep refuses before any run and names the points, the explorer
# refuses the edit that makes it so and says why.
# usage: test_resolution.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"

# the issue's 5 mm x 0.1 m bump: 18 steps at 0.05 ms and 400 km/h, 0.9 at 1 ms
cat >"$tmp/bump.scene" <<'SCENE'
[irregularity]
profile = bump
height = 5 mm
length = 0.1 m
position = 150 m

[run]
dt = 0.05 ms
SCENE
need='needs run\.dt <= 0\.0562 ms at this speed'
check "dt 0.05 ms: the bump is resolved, the scene is valid" \
	exit_code 0 "$maglev" check "$tmp/bump.scene"
check "run at dt 1 ms: exit 2" \
	exit_code 2 "$maglev" run "$tmp/bump.scene" --set "run.dt=1 ms"
check "run at dt 1 ms: the bump's key at its line, the dt it needs" \
	grep -Eq "bump\.scene:4: irregularity\.length: the bump \(0\.1 m\) is 0\.9 steps long, fewer than 16: $need" "$tmp/err"
check "run at dt 1 ms: nothing ran (no result line)" eval "! grep -q '^result' '$tmp/out'"
check "the 100 mm x 11 mm bump at 1 ms: refused, needs 0.00618 ms" \
	eval "'$maglev' run '$tmp/bump.scene' --set 'run.dt=1 ms' --set 'irregularity.length=11 mm' \
	--set 'irregularity.height=100 mm' -q 2>&1 | grep -q '^--set: irregularity.length: .*needs run.dt <= 0.00618 ms'"

# a sweep over 100-700 km/h at 0.05 ms: 500, 600 and 700 km/h are under 16 steps
check "sweep: refused before any run (exit 2, no CSV)" \
	exit_code 2 "$maglev" sweep "$tmp/bump.scene" --speed 100:700:100 --csv "$tmp/s.csv"
check "sweep: no CSV written" test ! -e "$tmp/s.csv"
check "sweep: runs 4, 5 and 6 named with the dt each needs" \
	eval "grep -c 'maglev sweep: run [456]: irregularity.length: .*needs run.dt <=' '$tmp/err' | grep -qx 3"
check "sweep: 700 km/h needs 0.0321 ms" grep -q "run 6: .*needs run.dt <= 0.0321 ms" "$tmp/err"
check "sweep: says how many points are not valid" grep -q "3 of 7 points are not valid" "$tmp/err"

# the explorer: an edit of run.dt to 1 ms is refused, with the reason on the message line
cat >"$tmp/e.keys" <<'KEYS'
key /
type run.dt
key Enter Enter
type 1 ms
key Enter
KEYS
if "$maglev" tui "$tmp/bump.scene" --script "$tmp/e.keys" --dump "$tmp/e.txt" \
	>"$tmp/tui.out" 2>&1; then
	check_showing "explorer: run.dt = 1 ms refused with the bump's reason" "$tmp/e.txt" \
		grep -q "run.dt = 1 ms refused (still 0.05 ms): irregularity.length: the bump" "$tmp/e.txt"
elif grep -qi "not built\|without" "$tmp/tui.out"; then
	skip "explorer: maglev was built without the explorer"
else
	bad "explorer: the key script did not run" "$tmp/tui.out"
fi
finish
