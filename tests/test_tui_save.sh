#!/usr/bin/env bash
# The explorer's save (s), its modes view when the girder's modes fail, and
# key-script limits, read from dumped screens and the files written.  Every
# scene is a copy in a temporary folder; "shipped" scenes are copies in a
# MAGLEV_DATA folder, so that nothing of the checkout is ever written.
# usage: test_tui_save.sh MAGLEV [FAIL_DGESV.so]   (run from the project root)
set -u
maglev=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
fail_dgesv=${2:-}
[ -n "$fail_dgesv" ] && fail_dgesv=$(cd "$(dirname "$fail_dgesv")" && pwd)/$(basename "$fail_dgesv")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
export LC_ALL=C.UTF-8
unset NO_COLOR MAGLEV_DATA
src=$(pwd)/scenes/default.scene
has() { grep -Fq -- "$2" "$1"; }
hasre() { grep -Eq -- "$2" "$1"; }

# tui NAME DIR [ARGS...] < script: runs the script in folder DIR, the final screen in
# $tmp/NAME.txt; the script's own dumps go where it says
tui() {
	local name=$1 dir=$2
	shift 2
	cat >"$tmp/$name.keys"
	(cd "$dir" && "$maglev" tui "$@" --script "$tmp/$name.keys" --dump "$tmp/$name.txt") \
		2>"$tmp/$name.err"
	local rc=$?
	if [ $rc -ne 0 ]; then bad "$name: exit status $rc" "$tmp/$name.err"; fi
}

# --- s on the user's own file: asks, n keeps it, y writes only the changed keys
mkdir "$tmp/own"
{
	sed 's/^speed = 400 km\/h$/speed   =  400 km\/h   ; the design speed/' "$src"
	printf '\n; the end: a comment after the last section\n'
} >"$tmp/own/my.scene"
cp "$tmp/own/my.scene" "$tmp/own/orig.scene"
tui own_n "$tmp/own" my.scene <<EOF
key /
type run.speed
key Enter Enter
type 450 km/h
key Enter
key s Enter n
EOF
check "save: n leaves the file as it was" cmp "$tmp/own/orig.scene" "$tmp/own/my.scene"
tui own "$tmp/own" my.scene <<EOF
key /
type run.speed
key Enter Enter
type 450 km/h
key Enter
key /
type vehicle.magnets
key Enter Enter
type 10
key Enter
key /
type run.approach
key Enter Enter
type 30 m
key Enter
wait
key s
dump $tmp/own_offer.txt
key Enter
dump $tmp/own_ask.txt
key n
dump $tmp/own_no.txt
key s Enter y
wait
EOF
check_showing "save: its own file is offered" "$tmp/own_offer.txt" \
	hasre "$tmp/own_offer.txt" '^save scene as: my\.scene'
check_showing "save over an existing file: asks first (y/n)" "$tmp/own_ask.txt" \
	hasre "$tmp/own_ask.txt" '^my\.scene exists: replace it \(y/n\)\?'
check_showing "save: n writes nothing" "$tmp/own_no.txt" has "$tmp/own_no.txt" "cancelled: nothing written"
check_showing "save: y writes, and says 3 keys edited in place" "$tmp/own.txt" \
	has "$tmp/own.txt" "saved my.scene (3 keys edited in place)"
# what a person would have written: two values replaced on their lines (the odd spacing and
# the trailing comment kept), run.approach added at the end of [run]
awk '{
	if ($0 ~ /^speed   =/) { print "speed   =  450 km/h   ; the design speed"; next }
	if ($0 == "magnets = 8") { print "magnets = 10"; next }
	print
	if ($0 ~ /^dt = /) print "approach = 30 m"
}' "$tmp/own/orig.scene" >"$tmp/want.scene"
if cmp -s "$tmp/want.scene" "$tmp/own/my.scene"; then
	ok "save: the file is the old one with the 3 keys edited in place, byte for byte"
else
	diff "$tmp/want.scene" "$tmp/own/my.scene" >"$tmp/own.diff"
	bad "save: the file is the old one with the 3 keys edited in place, byte for byte" \
		"$tmp/own.diff"
fi
check "save: no temporary file left" test "$(ls "$tmp/own" | wc -l)" -eq 2
"$maglev" check "$tmp/own/my.scene" --write "$tmp/a.scene" >/dev/null 2>&1
"$maglev" check "$src" --set run.speed=450km/h --set vehicle.magnets=10 --set run.approach=30m \
	--write "$tmp/b.scene" >/dev/null 2>&1
check "save: the saved file reads as the edited scene (maglev check --write of both agree)" \
	bash -c "[ -s '$tmp/a.scene' ] && cmp -s '$tmp/a.scene' '$tmp/b.scene'"

# --- a shipped scene is never written: s offers a new name in the working folder
mkdir -p "$tmp/data/scenes" "$tmp/work"
cp "$src" "$tmp/data/scenes/default.scene"
export MAGLEV_DATA=$tmp/data
ship_edit='key /
type run.speed
key Enter Enter
type 450 km/h
key Enter
wait'
tui ship "$tmp/work" default <<EOF
$ship_edit
key s
dump $tmp/ship_offer.txt
key Enter
wait
EOF
check_showing "shipped: the prompt offers ./default.scene and says why" "$tmp/ship_offer.txt" \
	hasre "$tmp/ship_offer.txt" '^save a copy \(default\.scene is shipped, not written\) as: \./default\.scene'
check "shipped: the shipped scene is untouched" cmp "$src" "$tmp/data/scenes/default.scene"
check "shipped: the copy is in the working folder" test -f "$tmp/work/default.scene"
check "shipped: the copy keeps the shipped file's comments, one line changed" \
	bash -c "[ \"\$(diff '$src' '$tmp/work/default.scene' | grep -c '^[<>]')\" -eq 2 ] &&
		grep -qx 'speed = 450 km/h' '$tmp/work/default.scene'"
tui ship2 "$tmp/work" "$tmp/data/scenes/default.scene" <<EOF
$ship_edit
key s
dump $tmp/ship2_offer.txt
key C-u
type $tmp/data/scenes/default.scene
key Enter
EOF
check_showing "shipped, by its path, ./default.scene taken: ./default-2.scene offered" \
	"$tmp/ship2_offer.txt" hasre "$tmp/ship2_offer.txt" 'as: \./default-2\.scene'
check_showing "shipped: typing its own path is refused" "$tmp/ship2.txt" \
	has "$tmp/ship2.txt" "not saved: the shipped scenes' folder is never written"
check "shipped: still untouched" cmp "$src" "$tmp/data/scenes/default.scene"
unset MAGLEV_DATA

# --- the modes view when the girder's modes fail: the message in its own column
if [ -n "$fail_dgesv" ] && [ -f "$fail_dgesv" ] && [ -z "${MAGLEV_VALGRIND:-}" ]; then
	mkdir "$tmp/modes"
	cp "$src" "$tmp/modes/d.scene"
	printf 'key 6\nwait\n' >"$tmp/modes.keys"
	(cd "$tmp/modes" && LD_PRELOAD=$fail_dgesv \
		ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0 \
		"$maglev" tui d.scene --script "$tmp/modes.keys" --dump "$tmp/modes.txt" 2>"$tmp/modes.err")
	check_showing "modes failed: the message's start, the poles' header beside it" "$tmp/modes.txt" \
		hasre "$tmp/modes.txt" "^the girder's modes: not computed: the +vehicle and loop: closed-loop poles$"
	check_showing "modes failed: the rest of the message wrapped on the next line" "$tmp/modes.txt" \
		hasre "$tmp/modes.txt" '^eigenvalue solver failed +f_n \[Hz\] +zeta +moves most$'
else
	skip "modes view with failing girder modes: no fail_dgesv.so given (or under valgrind)"
fi

# --- key script limits: resize says them
printf 'resize 5 1000\n' >"$tmp/big.keys"
"$maglev" tui "$src" --script "$tmp/big.keys" --dump "$tmp/big.txt" >/dev/null 2>"$tmp/big.err"
rc=$?
check "resize 5 1000: refused (exit 2)" test $rc -eq 2
check_showing "resize 5 1000: names the 500-row and 1000-column limits" "$tmp/big.err" \
	has "$tmp/big.err" "resize COLS ROWS: at most 1000 columns and 500 rows, at least 1 (got 5 columns, 1000 rows)"
printf 'resize 80\n' >"$tmp/half.keys"
"$maglev" tui "$src" --script "$tmp/half.keys" --dump "$tmp/half.txt" >/dev/null 2>"$tmp/half.err"
check_showing "resize 80: asks for two numbers" "$tmp/half.err" \
	has "$tmp/half.err" "resize COLS ROWS: two whole numbers (got '80')"
check "no dump after a refused script" test ! -e "$tmp/big.txt"

finish
