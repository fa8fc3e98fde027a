# Shared by every shell test (sourced after they set $tmp):
#   check DESCRIPTION COMMAND...   passes if COMMAND succeeds
#   check_showing DESCRIPTION FILE COMMAND...
#                                  the same, and shows FILE (a dumped screen) if it fails
#   skip DESCRIPTION               a check that cannot be made here: said, counted, not passed
#   ok DESCRIPTION / bad DESCRIPTION [FILE]
#                                  record a check decided by the test itself
#   exit_code WANT COMMAND...      succeeds if COMMAND exits WANT (output in $tmp/out, $tmp/err)
#   finish                         prints "N passed, M failed, K skipped" and fails if any failed
#   wait_for CONDITION [SECONDS]   polls CONDITION (eval'd) every 50 ms, up to SECONDS (10)
#   $slow                          1, or 20 under valgrind: scale for waits on the program
#   interrupt SIG COND SECS CMD... runs CMD in the background (stdout $tmp/out, stderr
#                                  $tmp/err), sends SIG once COND holds and SECS more
#                                  have passed, and sets $rc to CMD's exit code
# and for the explorer in a real terminal (tmux), after tmux_session NAME:
#   tm ARGS...                     tmux on this test's own server
#   screen                         the pane $S as text
#   shows TEXT / showsre REGEX     the pane holds it
#   within SECONDS COMMAND...      polls COMMAND every 0.1 s until it succeeds
# A test may define on_fail (called after a failure) to show what it saw.
pass=0
fail=0
skipped=0

on_fail() { :; }

ok() { # DESCRIPTION: a check that held
	echo "ok: $1"
	pass=$((pass + 1))
}
bad() { # DESCRIPTION [FILE]: a check that failed, FILE (a dumped screen, stderr) shown
	echo "FAIL: $1"
	if [ -n "${2:-}" ] && [ -f "$2" ]; then sed 's/^/    | /' "$2"; else on_fail; fi
	fail=$((fail + 1))
}

check() {
	local what=$1
	shift
	if "$@" >/dev/null 2>&1; then ok "$what"; else bad "$what"; fi
}

exit_code() {
	local want=$1
	shift
	"$@" >"$tmp/out" 2>"$tmp/err"
	[ $? -eq "$want" ]
}

check_showing() {
	local what=$1 file=$2
	shift 2
	if "$@" >/dev/null 2>&1; then ok "$what"; else bad "$what" "$file"; fi
}

skip() {
	echo "SKIP: $*"
	skipped=$((skipped + 1))
}

finish() {
	echo "$pass passed, $fail failed, $skipped skipped"
	[ "$fail" -eq 0 ]
}

# meson test --setup valgrind sets MAGLEV_VALGRIND: the program runs ~20x slower;
# --setup asan sets ASAN_OPTIONS: the instrumented debug build, ~5x
slow=${MAGLEV_VALGRIND:+20}
slow=${slow:-${ASAN_OPTIONS:+5}}
slow=${slow:-1}

wait_for() {
	local tries=$(( ${2:-10} * slow * 20 ))
	for _ in $(seq "$tries"); do
		eval "$1" && return 0
		sleep 0.05
	done
	return 1
}

# The signal goes only once the command has begun (COND: its temporary file or
# folder exists): earlier, a background job ignores SIGINT and the handler is
# not in place yet.
interrupt() {
	local sig=$1 cond=$2 settle=$3
	shift 3
	"$@" >"$tmp/out" 2>"$tmp/err" &
	local pid=$!
	wait_for "$cond"
	sleep "$settle"
	kill -"$sig" "$pid"
	wait "$pid"
	rc=$?
}

# ---- the explorer in a real terminal: tmux on a server of the test's own ----
tmux_session() { # NAME: the server's socket name; $S is the pane to read
	sock="$1-$$"
	S=${S:-t}
}
tm() { tmux -u -f /dev/null -L "$sock" "$@"; }
screen() { tm capture-pane -p -t "$S" 2>/dev/null; }
shows() { screen | grep -Fq -- "$1"; }
showsre() { screen | grep -Eq -- "$1"; }
# within SECONDS COMMAND...: no fixed sleeps, the machine may be loaded (scaled under valgrind)
within() {
	local end=$((${EPOCHREALTIME/./} + $1 * slow * 1000000))
	shift
	until "$@"; do
		[ "${EPOCHREALTIME/./}" -ge "$end" ] && return 1
		sleep 0.1
	done
}
