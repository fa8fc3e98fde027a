#!/usr/bin/env bash
# What each command maps (issue 26): the dynamic loader's own account
# (LD_DEBUG=files) of the libraries a process opens.  The commands that
# neither draw on the terminal nor solve with LAPACK (run of simple spans,
# check, params, --version) map neither libncursesw nor liblapacke (nor what
# LAPACK brings: libblas, libgfortran); the explorer maps ncursesw through its
# module (maglev-tui.so), poles and a run of continuous girders bind LAPACKE
# on first use (src/core/lapack.c), and say so when it cannot be loaded.
# usage: test_libs.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"

# the files the loader opened for COMMAND..., one "file=NAME [..]; needed by WHO" line each
mapped() {
	LD_DEBUG=files "$@" >/dev/null 2>"$tmp/ld.raw"
	grep -E 'file=[^ ]+ +\[[0-9]+\]; +(needed|dynamically loaded) by' "$tmp/ld.raw" >"$tmp/ld.log"
}
# the loader must have said something, or every "maps no ..." check would pass unseen
if ! mapped "$maglev" --version || ! grep -q 'file=libc.so' "$tmp/ld.log"; then
	skip_all "LD_DEBUG=files says nothing here (a static or setuid maglev?)"
fi

scene=$tmp/default.scene
cp scenes/default.scene "$scene"
heavy='file=lib(ncursesw|tinfo|lapacke|lapack|blas|gfortran|quadmath)\.so'
for c in "--version" "run $scene --quiet" "check $scene" "params" "scenes" "help run"; do
	mapped "$maglev" $c
	check "maglev $c: maps libc (the log is read)" grep -q 'file=libc.so' "$tmp/ld.log"
	check "maglev $c maps no libncursesw, liblapacke, libblas, libgfortran" \
		bash -c "! grep -qE '$heavy' '$tmp/ld.log'"
done

# a run of simple spans never solves with LAPACK: without one it runs the same
"$maglev" run "$scene" >"$tmp/run.lapack" 2>&1
check "run with MAGLEV_LAPACKE naming no library: exit 0" \
	exit_code 0 env MAGLEV_LAPACKE="$tmp/nowhere/liblapacke.so.3" "$maglev" run "$scene"
# (but its own time: "completed: N steps in T ms")
check "  the same summary, digit for digit (but the run's time)" \
	cmp -s <(grep -v ' steps in ' "$tmp/run.lapack") <(grep -v ' steps in ' "$tmp/out")

# poles binds LAPACKE on first use, through the table (dlopen), not a link
mapped "$maglev" poles "$scene"
check "poles maps liblapacke, loaded on use (dlopen), not needed by maglev" \
	grep -qE 'file=liblapacke\.so\.3 +\[[0-9]+\]; +dynamically loaded by' "$tmp/ld.log"
check "poles maps no libncursesw" bash -c "! grep -qE 'file=libncursesw' '$tmp/ld.log'"
"$maglev" poles "$scene" >"$tmp/poles.txt" 2>&1
check "poles: exit 0, the table of poles" grep -q '^ *Re \[1/s\]' "$tmp/poles.txt"
check "poles: the heave oscillation listed" grep -qi 'oscillation: .*heave' "$tmp/poles.txt"
check_refused "poles without liblapacke" 1 \
	"LAPACK could not be loaded: $tmp/nowhere/liblapacke.so.3: cannot open shared object file.*(apt-get install liblapacke)" \
	env MAGLEV_LAPACKE="$tmp/nowhere/liblapacke.so.3" "$maglev" poles "$scene"
check_refused "poles with a library that is not LAPACKE (libm)" 1 \
	"LAPACK could not be loaded: libm.so.6 has no LAPACKE_dgeev" \
	env MAGLEV_LAPACKE=libm.so.6 "$maglev" poles "$scene"

# continuous girders: their modes are LAPACK's, loaded for that run
girders=(--set guideway.continuous=2)
mapped "$maglev" run "$scene" --quiet "${girders[@]}"
check "a run of 2-span girders maps liblapacke (its modes)" \
	grep -qE 'file=liblapacke\.so\.3 .*dynamically loaded by' "$tmp/ld.log"
check_refused "a run of 2-span girders without liblapacke" 1 \
	"LAPACK could not be loaded: $tmp/nowhere/x.so" \
	env MAGLEV_LAPACKE="$tmp/nowhere/x.so" "$maglev" run "$scene" --quiet "${girders[@]}"
mapped "$maglev" check "$scene" "${girders[@]}"
check "check of 2-span girders maps no liblapacke (nothing solved)" \
	bash -c "! grep -qE '$heavy' '$tmp/ld.log'"

# the explorer: its own module, the only one that maps ncursesw
if [ -f "$(dirname "$maglev")/maglev-tui.so" ]; then
	printf 'wait\n' >"$tmp/keys"
	mapped "$maglev" tui "$scene" --script "$tmp/keys" --dump "$tmp/screen.txt"
	check "tui maps libncursesw through its module (needed by maglev-tui.so)" \
		grep -qE 'file=libncursesw[^ ]* .*needed by .*maglev-tui\.so' "$tmp/ld.log"
	check "tui: the screen dumped, the scene's run shown" grep -q 'default' "$tmp/screen.txt"
	check_refused "tui without its module" 1 \
		"maglev tui: the explorer module maglev-tui.so is missing: looked in $tmp/nowhere" \
		env MAGLEV_MODULE_DIR="$tmp/nowhere" "$maglev" tui "$scene" --script "$tmp/keys"
else
	skip "the explorer's module (this build has no explorer)"
fi
finish
