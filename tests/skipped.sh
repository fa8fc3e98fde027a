#!/usr/bin/env bash
# The checks meson test skipped, one a line ("TEST: ok N - CHECK # SKIP WHY"), read from
# a build's testlog.txt.  meson 1.0.1 counts a test as Skipped only when every check
# of it was skipped; one that skipped some says "OK, N subtests passed": this lists those.
# usage: tests/skipped.sh [BUILD]   (BUILD: build); exit 0, also when nothing was skipped
log=${1:-build}/meson-logs/testlog.txt
[ -f "$log" ] || { echo "$log: no test log (run meson test first)" >&2; exit 2; }
awk '/^test: / { t = $NF } /^ok [0-9]+ .*# SKIP|^1\.\.0 # SKIP/ { print t ": " $0; n++ }
	END { printf "%d skipped check(s)\n", n }' "$log"
