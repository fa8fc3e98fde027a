#!/usr/bin/env bash
# Benchmark: whole processes, start-up included: `maglev --version`
# against a bare C program built here (the floor of any process on this
# machine), `maglev run default` at 400 km/h and at 100 km/h, `maglev sweep
# default --speed 100:700:10`, `maglev poles default` (the one that opens
# LAPACK); the median of 21 runs each and, where GNU time is installed, the
# peak resident memory; then the shared libraries each maps (LD_DEBUG=files:
# ncursesw and LAPACK only where used, issue 26).  Prints; asserts nothing
# about times.
# usage: bench_startup.sh MAGLEV   (run from the project root)
set -eu
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf 'int main(void) { return 0; }\n' >"$tmp/bare.c"
cc -O2 -o "$tmp/bare" "$tmp/bare.c"
median() { # COMMAND...: the median wall time of 21 runs, in ms
	local i t0 t1 times=()
	"$@" >/dev/null 2>&1 || true
	for i in $(seq 21); do
		t0=${EPOCHREALTIME/./} # bash 5: no process of its own, unlike date
		"$@" >/dev/null 2>&1 || true
		t1=${EPOCHREALTIME/./}
		times+=($((t1 - t0)))
	done
	printf '%s\n' "${times[@]}" | sort -n | sed -n 11p | awk '{ printf "%.2f", $1 / 1000 }'
}
peak() { # COMMAND...: peak RSS in MiB (GNU time), or "?"
	if [ -x /usr/bin/time ]; then
		/usr/bin/time -f %M "$@" 2>&1 >/dev/null | tail -1 | awk '{ printf "%.1f", $1 / 1024 }'
	else
		echo "?"
	fi
}
bare=$(median "$tmp/bare")
printf '%-44s %8s ms  %6s MiB\n' "a bare C program" "$bare" "$(peak "$tmp/bare")"
row() {
	local label=$1
	shift
	local t
	t=$(median "$@")
	printf '%-44s %8s ms  %6s MiB  (%s x bare)\n' "$label" "$t" "$(peak "$@")" \
		"$(awk -v a="$t" -v b="$bare" 'BEGIN { printf "%.1f", a / b }')"
}
row "maglev --version" "$maglev" --version
row "maglev run default (400 km/h)" "$maglev" run default --quiet
row "maglev run default at 100 km/h" "$maglev" run default --set run.speed=100km/h --quiet
row "maglev sweep default --speed 100:700:10" "$maglev" sweep default --speed 100:700:10 --quiet
row "maglev check default" "$maglev" check default
row "maglev poles default (opens LAPACK)" "$maglev" poles default
libs() { # COMMAND...: the shared libraries the loader opened, by name
	LD_DEBUG=files "$@" 2>&1 >/dev/null | grep -oE 'file=[^ ]+ +\[[0-9]+\]; +(needed|dynamically)' |
		sed 's/^file=//; s/ .*//; s|.*/||' | sort -u | tr '\n' ' '
}
for c in "--version" "run default --quiet" "check default" "poles default"; do
	l=$(libs "$maglev" $c)
	printf '%-44s %2d libraries: %s\n' "maglev $c maps" "$(wc -w <<<"$l")" "$l"
done
