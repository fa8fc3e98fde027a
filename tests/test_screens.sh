#!/usr/bin/env bash
# Whole-screen goldens (as tig's test/*/ *.screen): each tests/screens/NAME.keys
# is one scenario, a key script that `maglev tui` runs on a copy of the default
# scene; the final screen must be tests/screens/NAME.screen, every character
# of it: the layout, where single-line greps (test_tui.sh) check behaviour.
# The one thing that varies, a wall time ("in 192 ms", "in 4.61 s"), is masked.
# A scenario's "# args: ..." line adds to the command (--size 40x10).
# A layout changed on purpose: MAGLEV_REGEN_SCREENS=1 meson test -C build screens
# rewrites the goldens (each shown as skipped), then review them with git diff.
# usage: test_screens.sh MAGLEV   (run from the project root)
set -u
maglev=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
export LC_ALL=C.UTF-8
unset NO_COLOR
mkdir "$tmp/scenes"
cp scenes/default.scene "$tmp/scenes/" # the explorer opens a copy, the title shows the same path

mask() { sed -E 's/in [0-9.]+ m?s +/in T ms /; s/in [0-9.]+ m?s$/in T s/'; }
size_of() { # SCENARIO: its COLSxROWS, 80x24 unless its args say --size
	local s
	s=$(sed -n 's/^# args: .*--size \([0-9]*x[0-9]*\).*/\1/p' "$1")
	echo "${s:-80x24}"
}

for keys in "$screens_dir"/*.keys; do
	name=$(basename "$keys" .keys)
	read -ra args <<<"$(sed -n 's/^# args: //p' "$keys")"
	(cd "$tmp" && "$maglev" tui scenes/default.scene "${args[@]}" --script "$keys" \
		--dump "$tmp/$name.txt" >"$tmp/$name.out" 2>"$tmp/$name.err")
	rc=$?
	if [ $rc -ne 0 ]; then
		bad "$name: exit status $rc, wanted 0" "$tmp/$name.err"
		continue
	fi
	size=$(size_of "$keys")
	check_showing "$name: the dump is $size (${size#*x} lines, none wider than ${size%x*})" \
		"$tmp/$name.txt" test "$(wc -l <"$tmp/$name.txt")" -eq "${size#*x}" -a \
		"$(wc -L <"$tmp/$name.txt")" -le "${size%x*}"
	mask <"$tmp/$name.txt" >"$tmp/$name.screen"
	same_screen "$name" "$tmp/$name.screen"
done

for golden in "$screens_dir"/*.screen; do
	name=$(basename "$golden" .screen)
	check "$name.screen has its scenario, $name.keys" test -f "$screens_dir/$name.keys"
done
finish
