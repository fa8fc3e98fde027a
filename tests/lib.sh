# Shared by every shell test (sourced after they set $tmp and their EXIT trap).
# Every test speaks TAP (meson's protocol : 'tap'): one line per check,
#   ok N - DESCRIPTION            a check that held
#   not ok N - DESCRIPTION        a check that failed (and on stderr, with what it saw)
#   ok N - DESCRIPTION # SKIP WHY a check that cannot be made here: shown, never a pass
# and the plan "1..N" at the end (finish).  Anything else the test prints on
# stdout is a '# ' comment.  A test that ends before finish says "Bail out!".
#   check DESCRIPTION COMMAND...   passes if COMMAND succeeds
#   check_showing DESCRIPTION FILE COMMAND...
#                                  the same, and shows FILE (a dumped screen) if it fails
#   skip DESCRIPTION               a check that cannot be made here ("what (why)")
#   skip_all WHY                   the whole test cannot run here: "1..0 # SKIP WHY", exit 0
#   ok DESCRIPTION / bad DESCRIPTION [FILE]
#                                  record a check decided by the test itself
#   finish                         the plan and "N passed, M failed, K skipped"; fails if any failed
#   exit_code WANT COMMAND...      succeeds if COMMAND exits WANT (output in $tmp/out, $tmp/err)
#   said TEXT [FILE]               FILE ($tmp/err) holds TEXT
#   refused_by WANT PATTERN COMMAND...
#                                  COMMAND exits WANT and says PATTERN (grep BRE) on stderr
#   check_refused DESCRIPTION WANT PATTERN COMMAND...
#                                  two checks: "DESCRIPTION: exit WANT", "DESCRIPTION: says so"
#   same_screen NAME FILE          FILE is tests/screens/NAME.screen, or the diff is shown;
#                                  MAGLEV_REGEN_SCREENS=1 writes the golden instead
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
#   title_is REGEX                 within 5 s, the pane's first line matches REGEX
#   restored STATUS                the explorer ended with STATUS, the shell after it ran,
#                                  the tty as before (tty_back) and nothing of ours shown;
#                                  the shell wrote $tty_dir/before, after, rc ($tty_dir: $tmp)
# A test may define on_fail (called after a failure) to show what it saw.
pass=0
fail=0
skipped=0
checks=0
_finished=

on_fail() { :; }

exec 3>&1                                   # the TAP stream: the test's own stdout
exec 1> >(sed -u 's/^/# /' >&3)             # everything else printed is a comment
comment() { sed 's/^/# /' >&3; }            # stdin, as '# ' lines after the last check
# what a failed check saw goes to stderr: meson test --print-errorlogs shows a TAP
# test's stderr (its stdout it has read as checks), and testlog.txt keeps both
seen() { sed 's/^/    | /' >&2; }

ok() { # DESCRIPTION: a check that held
	checks=$((checks + 1))
	echo "ok $checks - $1" >&3
	pass=$((pass + 1))
}
bad() { # DESCRIPTION [FILE]: a check that failed, FILE (a dumped screen, stderr) shown
	checks=$((checks + 1))
	echo "not ok $checks - $1" >&3
	echo "not ok $checks - $1" >&2
	if [ -n "${2:-}" ] && [ -f "$2" ]; then seen <"$2"; else on_fail 2>&1 | seen; fi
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

skip() { # "WHAT (WHY)": ok N - WHAT # SKIP WHY
	local what="$*" why=
	if [[ $what =~ ^(.*[^ ])\ *\((.*)\)$ ]]; then
		what=${BASH_REMATCH[1]}
		why=${BASH_REMATCH[2]}
	fi
	checks=$((checks + 1))
	echo "ok $checks - $what # SKIP ${why:-cannot be checked here}" >&3
	skipped=$((skipped + 1))
}

skip_all() { # WHY: nothing of this test can run here
	echo "1..0 # SKIP $*" >&3
	_finished=1
	exit 0
}

finish() {
	echo "1..$checks" >&3
	echo "# $pass passed, $fail failed, $skipped skipped" >&3
	_finished=1
	[ "$fail" -eq 0 ]
}

# A test that stops before finish (set -u, a crash of bash) is not a pass
_unfinished() {
	[ -n "$_finished" ] || echo "Bail out! ended after check $checks, before finish" >&3
}
_prev_exit_trap() { eval "set -- $(trap -p EXIT)"; printf '%s' "${3:-}"; }
trap "_unfinished; $(_prev_exit_trap)" EXIT

said() { grep -qF -- "$1" "${2:-$tmp/err}"; }

refused_by() { # WANT PATTERN COMMAND...: exit WANT, PATTERN on stderr ($tmp/out, $tmp/err)
	local want=$1 pattern=$2
	shift 2
	exit_code "$want" "$@" && grep -q -- "$pattern" "$tmp/err"
}

check_refused() { # DESCRIPTION WANT PATTERN COMMAND...
	local what=$1 want=$2 pattern=$3
	shift 3
	check "$what: exit $want" exit_code "$want" "$@"
	check_showing "$what: says so" "$tmp/err" grep -q -- "$pattern" "$tmp/err"
}

# ---- whole-screen goldens: tests/screens/NAME.screen ----
screens_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/screens
same_screen() { # NAME FILE: a check; on a difference the diff, golden first
	local name=$1 got=$2 want=$screens_dir/$1.screen
	if [ "${MAGLEV_REGEN_SCREENS:-}" = 1 ]; then
		cp "$got" "$want"
		skip "screen $name is the golden (rewritten: MAGLEV_REGEN_SCREENS=1)"
	elif [ ! -f "$want" ]; then
		bad "screen $name: no golden tests/screens/$name.screen (MAGLEV_REGEN_SCREENS=1 writes it); got:" "$got"
	elif cmp -s "$want" "$got"; then
		ok "screen $name: the whole screen as tests/screens/$name.screen"
	else
		bad "screen $name: the whole screen as tests/screens/$name.screen (MAGLEV_REGEN_SCREENS=1 rewrites it)"
		{ diff -u --label "golden $name.screen" --label "got" "$want" "$got" || :; } | seen
	fi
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
title_line_is() { screen | head -1 | grep -Eq -- "$1"; }
title_is() { within 5 title_line_is "$1"; }
# ended: the explorer is gone and the shell after it has run
ended() { within 15 test -s "${tty_dir:-$tmp}/after" && within 5 shows SHELL-AGAIN; }
tty_back() { cmp -s "${tty_dir:-$tmp}/before" "${tty_dir:-$tmp}/after"; } # a test may check more
restored() { # STATUS
	ended && [ "$(cat "${tty_dir:-$tmp}/rc")" = "$1" ] && tty_back && ! shows "1 run 2"
}
