# Shared by the shell tests (sourced after they set $tmp):
#   check DESCRIPTION COMMAND...   passes if COMMAND succeeds
#   exit_code WANT COMMAND...      succeeds if COMMAND exits WANT (output in $tmp/out, $tmp/err)
#   finish                         prints "N passed, M failed" and fails if any failed
#   wait_for CONDITION [SECONDS]   polls CONDITION (eval'd) every 50 ms, up to SECONDS (10)
#   $slow                          1, or 20 under valgrind: scale for waits on the program
#   interrupt SIG COND SECS CMD... runs CMD in the background (stdout $tmp/out, stderr
#                                  $tmp/err), sends SIG once COND holds and SECS more
#                                  have passed, and sets $rc to CMD's exit code
# A test may define on_fail (called after a failure) to show what it saw.
pass=0
fail=0

on_fail() { :; }

check() {
	local what=$1
	shift
	if "$@" >/dev/null 2>&1; then
		echo "ok: $what"
		pass=$((pass + 1))
	else
		echo "FAIL: $what"
		on_fail
		fail=$((fail + 1))
	fi
}

exit_code() {
	local want=$1
	shift
	"$@" >"$tmp/out" 2>"$tmp/err"
	[ $? -eq "$want" ]
}

finish() {
	echo "$pass passed, $fail failed"
	[ "$fail" -eq 0 ]
}

# meson test --setup valgrind sets MAGLEV_VALGRIND: the program runs ~20x slower
slow=${MAGLEV_VALGRIND:+20}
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
