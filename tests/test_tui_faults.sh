#!/usr/bin/env bash
# The explorer in a real terminal (tmux) when things go wrong: fatal signals,
# hang-up and SIGTERM (unsaved edits kept), Ctrl-Z, a terminal too small or
# resized to 1x1, locales that are not UTF-8, terminals it cannot drive, no
# terminal at all, a flood of keys and absurd values.  Every case ends with
# the terminal as it was: `stty -g` unchanged, the cursor shown, out of the
# alternate screen and of application cursor keys.  Skipped as a whole ("1..0 # SKIP") without tmux.
# usage: test_tui_faults.sh MAGLEV   (run from the project root)
set -u
maglev=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
command -v tmux >/dev/null || { echo "1..0 # SKIP no tmux"; exit 0; }
tmp=$(mktemp -d)
mpid=
cleanup() {
	tm kill-server 2>/dev/null
	# an explorer that outlived its terminal (a failed hang-up check) is ours to end
	[ -n "$mpid" ] && kill -KILL "$mpid" 2>/dev/null
	rm -rf "$tmp" "${TMUX_TMPDIR:-/tmp}/tmux-$(id -u)/$sock"
}
trap cleanup EXIT
. "$(dirname "$0")/lib.sh"
tmux_session maglev-faults

on_fail() {
	screen | sed 's/^/    | /'
	[ -s "$d/err" ] && sed 's/^/    stderr: /' "$d/err"
	return 0
}
flag() { tm display -p -t "$S" "#{$1}" 2>/dev/null; }

# launch WxH [VAR=value | -u VAR]... -- ARGS...: `maglev ARGS` in a fresh WxH pane (session $S,
# files in $d); its output is also kept raw in $d/raw.  The shell around it records stty -g
# before and after, the exit status and stderr ($d/err; with ERR=tty it stays on the terminal).
# REDIR is added to the command line (e.g. '</dev/null', '| cat'), WRAP goes before maglev (a
# command that execs it); JOBS=1 turns on job control, for Ctrl-Z.
n=0
S=
d=
launch() {
	local size=$1 envs=() old=$S try
	shift
	while [ "$1" != -- ]; do
		envs+=("$1")
		shift
	done
	shift
	n=$((n + 1))
	S=c$n
	d=$tmp/$S
	tty_dir=$d
	mkdir -p "$d"
	{
		echo "while [ ! -e '$d/go' ]; do sleep 0.05; done"
		[ "${JOBS:-}" = 1 ] && echo "set -m"
		echo "stty -g >'$d/before'"
		echo "ulimit -c 0"
		printf 'env'
		[ ${#envs[@]} -gt 0 ] && printf ' %q' "${envs[@]}"
		[ -n "${WRAP:-}" ] && printf ' %s' "$WRAP"
		printf ' %q' "$maglev" "$@"
		[ "${ERR:-}" = tty ] || printf " 2>'%s'" "$d/err"
		echo " ${REDIR:-}"
		if [ "${JOBS:-}" = 1 ]; then # stopped: record, wait for a line, go on
			echo "echo \$? >'$d/rc_stop'; stty -g >'$d/stopped'; echo STOPPED-SHELL"
			echo "read -r _; fg"
		fi
		echo "echo \${PIPESTATUS[0]} >'$d/rc'"
		echo "stty -g >'$d/after'"
		echo "echo SHELL-AGAIN"
		echo "sleep 600"
	} >"$d/run.sh"
	# the new session first: the server stays up (a server that has just exited may refuse one)
	for try in 1 2 3 4 5 6 7 8 9 10; do
		tm new-session -d -s "$S" -x "${size%x*}" -y "${size#*x}" -c "$PWD" \
			"bash '$d/run.sh'" 2>/dev/null && break
		sleep 0.2
	done
	[ -n "$old" ] && tm kill-session -t "$old" 2>/dev/null
	tm pipe-pane -o -t "$S" "cat >'$d/raw'"
	touch "$d/go"
	mpid=
}
utf8=(TERM=xterm-256color LC_ALL=C.UTF-8)
# every case opens a copy of the default scene: an autosave, if any, is written beside it
cp scenes/default.scene "$tmp/s.scene"
opened() { within 15 shows "1 run 2"; } # the tabs, whole or by their keys (a long path)
# goto_row KEY [KEYS...]: / finds the parameter's row, then the keys
goto_row() {
	local row=$1
	shift
	tm send-keys -t "$S" / && tm send-keys -t "$S" -l "$row" && tm send-keys -t "$S" Enter "$@"
}
# the explorer's pid, once it runs
find_pid() {
	local pp
	pp=$(flag pane_pid)
	mpid=$(pgrep -P "$pp" -f -- "$maglev" | head -1)
	[ -n "$mpid" ]
}
tty_back() { # the terminal as it was before the explorer (restored, ended: tests/lib.sh)
	cmp -s "$d/before" "$d/after" && [ "$(flag alternate_on)" = 0 ] &&
		[ "$(flag cursor_flag)" = 1 ] && [ "$(flag keypad_cursor_flag)" = 0 ]
}
err_line() { # stderr is one line, with the text
	[ "$(wc -l <"$d/err")" -eq 1 ] && grep -Fq -- "$1" "$d/err"
}
raw_ascii() { [ -s "$d/raw" ] && [ "$(LC_ALL=C tr -d '\000-\177' <"$d/raw" | wc -c)" -eq 0 ]; }
# nothing reached the terminal but the shell's own line after the explorer
raw_silent() { [ "$(tr -d '\r' <"$d/raw")" = SHELL-AGAIN ]; }

# ---- 1. fatal signals: the terminal given back, one line on stderr, death by that signal
for sig in SEGV ABRT BUS FPE ILL USR1; do
	signo=$(kill -l "$sig")
	if [ "$sig" = SEGV ]; then # stderr on the terminal, as a user has it
		ERR=tty launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
	else
		launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
	fi
	opened && find_pid
	if [ "$sig" = ABRT ]; then # a run in progress (1/10 speed) and the cursor in an editor
		tm send-keys -t "$S" P P
		within 10 shows "1/10 speed"
		goto_row run.speed Enter
		within 10 shows "type a value with its unit"
	fi
	kill -"$sig" "$mpid"
	check "SIG$sig: terminal restored, exit status $((128 + signo)) (death by the signal)" \
		restored $((128 + signo))
	if [ "$sig" = SEGV ]; then
		check "SIGSEGV: one line on the restored terminal names it" \
			test "$(screen | grep -c 'maglev tui: fatal signal SIGSEGV')" -eq 1
	else
		check "SIG$sig: one line on stderr names it" \
			err_line "maglev tui: fatal signal SIG$sig"
	fi
done

# ---- 2. hang-up and SIGTERM: exit 128 + the signal; edits not saved are kept in SCENE.autosave
edit_speed() { # run.speed 400 -> 410 km/h, not saved
	goto_row run.speed Right
	within 10 shows "run.speed = 410 km/h (was 400 km/h)"
}
for sig in HUP TERM; do
	rm -f "$tmp/s.scene.autosave"
	launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
	opened && find_pid && edit_speed
	kill -"$sig" "$mpid"
	signo=$(kill -l "$sig")
	check "SIG$sig: exit $((128 + signo)) (128 + SIG$sig), terminal restored" restored $((128 + signo))
	check "SIG$sig: the unsaved edit is in s.scene.autosave" \
		grep -Eq '^ *speed *= *410 km/h' "$tmp/s.scene.autosave"
	check "SIG$sig: stderr says where" err_line "$tmp/s.scene.autosave"
	check "SIG$sig: the autosave reads as a scene" "$maglev" check "$tmp/s.scene.autosave"
	check "SIG$sig: the scene file itself is untouched" \
		cmp -s scenes/default.scene "$tmp/s.scene"
done
launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
opened
check "next start: the autosave is offered" within 10 shows "s.scene.autosave"
tm send-keys -t "$S" q
ended
rm -f "$tmp/s.scene.autosave"
launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
opened && find_pid && kill -TERM "$mpid"
check "SIGTERM, nothing edited: exit 143, terminal restored" restored 143
check "SIGTERM, nothing edited: no autosave" test ! -e "$tmp/s.scene.autosave"

gone() { ! kill -0 "$mpid" 2>/dev/null; }
launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
opened && find_pid && edit_speed
tm kill-server # the terminal goes away (as an ssh connection drops)
check "terminal gone: the explorer exits" within 10 gone
check "terminal gone: the unsaved edit is in s.scene.autosave" \
	within 5 grep -Eq '^ *speed *= *410 km/h' "$tmp/s.scene.autosave"
rm -f "$tmp/s.scene.autosave"
if perl -MPOSIX -e1 2>/dev/null; then
	# no SIGHUP reaches it (blocked): it must see the hang-up on its input, not spin
	WRAP="perl -MPOSIX -e 'sigprocmask(SIG_BLOCK, POSIX::SigSet->new(SIGHUP)); exec @ARGV'" \
		launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
	opened && find_pid
	tm kill-server
	check "terminal gone, SIGHUP blocked: the explorer exits" within 10 gone
	gone || kill -KILL "$mpid" 2>/dev/null
else
	skip "no perl POSIX: the hang-up without SIGHUP is not checked"
fi
mpid=

# ---- the scene's folder cannot be written: the edits go to the state folder, offered from there
mkdir -p "$tmp/ro" "$tmp/state"
cp scenes/default.scene "$tmp/ro/s.scene"
mkdir "$tmp/ro/s.scene.autosave" # the name taken: root may write into a read-only folder
chmod 555 "$tmp/ro"
state="$tmp/state/maglev/$(realpath "$tmp/ro/s.scene" | tr / %).autosave"
launch 80x24 "${utf8[@]}" XDG_STATE_HOME="$tmp/state" -- tui "$tmp/ro/s.scene"
opened && find_pid && edit_speed
kill -HUP "$mpid"
check "read-only folder, SIGHUP: exit 129, terminal restored" restored 129
check "read-only folder: the unsaved edit is in the state folder" \
	grep -Eq '^ *speed *= *410 km/h' "$state"
check "read-only folder: stderr says where" err_line "$state"
launch 80x24 "${utf8[@]}" XDG_STATE_HOME="$tmp/state" -- tui "$tmp/ro/s.scene"
opened
check "next start: the state folder's autosave is offered" \
	within 10 shows "o opens the edits an earlier session did not save: "
tm send-keys -t "$S" o
check "o: the prompt holds the autosave, not the scene" \
	within 10 showsre '^open scene: .*%s\.scene\.autosave'
tm send-keys -t "$S" Enter
check "Enter: the edits are back, as edits of the scene" \
	within 10 shows "the unsaved edits are back (s saves them)"
check "the title: the scene itself, modified" within 5 showsre "^ maglev $tmp/ro/s\.scene \[modified\]"
goto_row run.speed
check "the edited speed is back" within 10 showsre '^>speed +410 km/h'
tm send-keys -t "$S" q q
check "q q: exit 0, terminal restored" restored 0
check "the scene in the read-only folder is untouched" cmp -s scenes/default.scene "$tmp/ro/s.scene"
chmod 755 "$tmp/ro"

# ---- Ctrl-C with unsaved edits asks once more; a second keeps them; SIGQUIT is 131
rm -f "$tmp/s.scene.autosave"
launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
opened && find_pid && edit_speed
tm send-keys -t "$S" C-c
check "Ctrl-C with unsaved edits: asks once more" within 10 shows "unsaved edits: C-c again quits"
check "Ctrl-C with unsaved edits: still running" kill -0 "$mpid"
tm send-keys -t "$S" C-c
check "Ctrl-C again: exit 130 (128 + SIGINT), terminal restored" restored 130
check "Ctrl-C again: the unsaved edit is in s.scene.autosave" \
	grep -Eq '^ *speed *= *410 km/h' "$tmp/s.scene.autosave"
rm -f "$tmp/s.scene.autosave"
launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
opened && find_pid && kill -QUIT "$mpid"
check "SIGQUIT: exit 131 (128 + SIGQUIT), terminal restored" restored 131

# ---- Ctrl-Z: the shell gets a sane terminal; fg brings the explorer back
JOBS=1 launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
opened
stopped() { within 10 test -s "$d/stopped" && [ "$(cat "$d/rc_stop")" = 148 ]; }
stopped_sane() {
	cmp -s "$d/before" "$d/stopped" && [ "$(flag alternate_on)$(flag cursor_flag)" = 01 ]
}
tm send-keys -t "$S" C-z
check "Ctrl-Z: the shell is back (exit status 148: stopped)" stopped
check "Ctrl-Z: its terminal as before" stopped_sane
tm send-keys -t "$S" Enter
check "fg: the explorer is back" within 10 shows "1 run 2"
tm send-keys -t "$S" q
check "fg, then q: exit 0, terminal restored" restored 0

# ---- 3. too small: a centred message, no crash; it comes back when enlarged
small_msg() { # the screen shows only the message, centred, for a WxH pane
	local w=$1 h=$2 s
	s=$(screen)
	# the message, and nothing else
	[ "$(printf '%s\n' "$s" | grep -cv '^ *$')" -le 3 ] || return 1
	printf '%s\n' "$s" | grep -Eq "^ +maglev needs at least 80x19$" || return 1
	printf '%s\n' "$s" | grep -Eq "^ +\(this is ${w}x${h}\)$" || return 1
	# centred: as many blanks to the left as to the right, give or take one
	local line lead
	line=$(printf '%s\n' "$s" | grep -E "this is ${w}x${h}")
	lead=${line%%[! ]*}
	[ $((${#lead} - (w - ${#line}))) -le 1 ] && [ $((${#lead} - (w - ${#line}))) -ge -1 ]
}
launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
opened && find_pid
tm resize-window -t "$S" -x 40 -y 10
check "resized to 40x10: a centred message with both sizes" within 10 small_msg 40 10
tm send-keys -t "$S" j j Right Enter
sleep 1 # an absence cannot be polled for; test_tui.sh checks it exactly, headless
check "40x10: keys other than q do nothing" within 1 small_msg 40 10
tm resize-window -t "$S" -x 80 -y 24
check "back to 80x24: the explorer again" within 10 title_is '^ maglev .{50,66}\? help ?$'
check "back to 80x24: nothing was changed by the keys" within 5 showsre '^>spans +12 '
for size in 79x24 80x18 1x1 2x1 1x30 200x1 12x4; do
	tm resize-window -t "$S" -x "${size%x*}" -y "${size#*x}"
	check "resized to $size: still running" bash -c "sleep 0.3; kill -0 $mpid"
done
tm resize-window -t "$S" -x 80 -y 19
check "80x19, the smallest: the explorer" within 10 title_is '^ maglev .*\? help ?$'
tm send-keys -t "$S" p
check "80x19: the channel menu fits" within 10 shows "Space toggles, Esc closes"
tm send-keys -t "$S" Escape
tm resize-window -t "$S" -x 80 -y 24
check "from 1x1 back to 80x24: the explorer again" within 10 title_is '^ maglev .{50,66}\? help ?$'
tm send-keys -t "$S" q
check "q: exit 0, terminal restored" restored 0
launch 40x10 "${utf8[@]}" -- tui "$tmp/s.scene"
check "started at 40x10: the message" within 15 small_msg 40 10
tm resize-window -t "$S" -x 80 -y 24
check "then enlarged: the explorer" within 15 title_is '^ maglev .{50,66}\? help ?$'
tm send-keys -t "$S" q
check "q: exit 0, terminal restored" restored 0
launch 40x10 "${utf8[@]}" -- tui "$tmp/s.scene"
within 15 small_msg 40 10
tm send-keys -t "$S" q
check "q quits while too small, terminal restored" restored 0

# ---- 4. locales that are not UTF-8: only ASCII reaches the terminal
ascii_screen() { # an ASCII plot and the panel separator; no '?' but the two of "? help"
	showsre '^\[guideway\] +\|route' && showsre "[|'_-]{3}" &&
		[ "$(screen | tr -cd '?' | wc -c)" -eq 2 ]
}
locale_case() { # NAME ENV...
	local name=$1
	shift
	launch 80x24 "$@" TERM=xterm-256color -- tui "$tmp/s.scene"
	check "$name: the explorer opens" opened
	check "$name: the run completes" within 15 shows "run 1 completed"
	tm send-keys -t "$S" p # the channel menu: a box
	check "$name: the channel menu, boxed in ASCII" \
		within 10 showsre '\+-+ plotted channels -+\+'
	tm send-keys -t "$S" Escape q
	check "$name: exit 0, terminal restored" restored 0
	check "$name: every byte written is ASCII" raw_ascii
}
locale_case "LC_ALL=C" LC_ALL=C
# µ typed in the C locale: kept (30 µm is 3e-05 m, refused), shown as ?, and the keys after it read
launch 80x24 TERM=xterm-256color LC_ALL=C -- tui "$tmp/s.scene"
opened
goto_row guideway.span_length Enter
tm send-keys -t "$S" -l "30 µm"
tm send-keys -t "$S" Enter
check "LC_ALL=C: µ typed is kept, shown as ?" within 10 shows "guideway.span_length = 30 ?m refused"
goto_row vehicle.gap Right
check "LC_ALL=C: the keys after it are still read" within 10 shows "vehicle.gap = 16 mm (was 15 mm)"
tm send-keys -t "$S" q q
check "LC_ALL=C: q q, exit 0, terminal restored" restored 0
locale_case "LANG=C (LC_ALL unset)" -u LC_ALL -u LC_CTYPE LANG=C # env: options first
launch 80x24 TERM=xterm-256color LC_ALL=C -- tui "$tmp/s.scene"
opened && within 15 shows "run 1 completed"
check "LC_ALL=C: the whole screen is ASCII" ascii_screen
tm send-keys -t "$S" q
within 15 test -s "$d/after"
mkdir -p "$tmp/locale"
if localedef -i en_US -f ISO-8859-1 "$tmp/locale/en_US.ISO-8859-1" >/dev/null 2>&1 ||
	[ -d "$tmp/locale/en_US.ISO-8859-1" ]; then
	locale_case "LC_ALL=en_US.ISO-8859-1 (latin1)" LOCPATH="$tmp/locale" LC_ALL=en_US.ISO-8859-1
else
	skip "no ISO-8859-1 locale (localedef failed): the latin1 case is not checked"
fi

# ---- 5. terminals it cannot drive, and no terminal: exit 2, a reason, nothing written
term_case() { # NAME MESSAGE ENV...
	local name=$1 msg=$2
	shift 2
	launch 80x24 "$@" LC_ALL=C.UTF-8 -- tui "$tmp/s.scene"
	check "$name: exit 2, terminal untouched" restored 2
	check "$name: says why" err_line "$msg"
	check "$name: nothing written to the terminal" raw_silent
}
term_case "TERM=dumb" "TERM=dumb has no cursor addressing" TERM=dumb
check "TERM=dumb: suggests maglev run" grep -Fq 'maglev run' "$d/err"
term_case "TERM=unknown-xyz" "TERM=unknown-xyz: not in the terminal database" TERM=unknown-xyz
term_case "TERM unset" "TERM is not set" -u TERM
term_case "TERM empty" "TERM is not set" TERM=
REDIR='</dev/null' term_case "stdin not a terminal" "needs a terminal: stdin is not one" TERM=xterm
REDIR='| cat' term_case "stdout not a terminal" "needs a terminal: stdout is not one" TERM=xterm

# ---- a flood of keys: 500 at once, answered, nothing lost in the terminal
launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
opened && within 15 shows "run 1 completed"
goto_row run.speed
keys=()
for i in $(seq 100); do keys+=(Right Left j k Tab); done
tm send-keys -t "$S" "${keys[@]}"
# then an edit no key of the flood makes: it shows once the flood is taken
tm send-keys -t "$S" 1
goto_row vehicle.gap Right
check "500 keys: all taken, and the next key answered" \
	within 30 shows "vehicle.gap = 16 mm (was 15 mm)"
check "500 keys: the run after them completes" within 30 showsre '^run [0-9]+ completed'
tm send-keys -t "$S" q
check "500 keys, then q: asks first (the scene has unsaved edits)" \
	within 10 shows "unsaved edits: q again quits without them"
tm send-keys -t "$S" q
check "and q again: exit 0, terminal restored" restored 0

# ---- absurd values: refused in place with the reason, the row unchanged
launch 80x24 "${utf8[@]}" -- tui "$tmp/s.scene"
opened && within 15 shows "run 1 completed"
goto_row run.speed
long=$(head -c 10240 /dev/zero | tr '\0' 7)
# refused_why TEXT REASON: the message refuses that text (a long one: its length) for that reason
refused_why() { screen | grep -F -- "run.speed = $1 refused" | grep -Fq -- "$2"; }
for v in 1e308 -0 nan inf 1e-320 '' "$long" 'x y z'; do
	case $v in
	1e308) why="must be <= 1080 km/h" ;;
	-0) why="must be > 0 km/h" ;;
	nan | inf) why="must be a finite number" ;;
	1e-320 | 7*) why="beyond what a double holds" ;;
	'') why="missing value" ;;
	*) why="is not a number" ;;
	esac
	tm send-keys -t "$S" Enter C-u
	[ -n "$v" ] && tm send-keys -t "$S" -l -- "$v"
	tm send-keys -t "$S" Enter
	shown=$v
	[ ${#v} -gt 24 ] && shown="(4095 characters)" # as much as the line editor holds
	check "run.speed = '$shown': refused, with the reason on screen" \
		within 15 refused_why "$shown" "$why"
	check "run.speed = '$shown': the row keeps 400 km/h" showsre '^>speed +400 km/h '
done
check "after the absurd values: still running" find_pid
tm send-keys -t "$S" q
check "then q: exit 0, terminal restored" restored 0

# ---- a rail that takes ~20 s to make (1e5 waves down to 2 cm): nothing waits for it.  The
# bound, 2 s (times valgrind's slow-down): quitting takes milliseconds here, the synthesis
# ~20 s, and before the fix `maglev run` took 19 s to stop, the explorer 100 s to quit.
"$maglev" check scenes/default.scene --set irregularity.waves=100000 \
	--set irregularity.wavelength_min=0.02m --set run.dt=0.02ms --write "$tmp/rich.scene" >/dev/null
launch 80x24 "${utf8[@]}" -- tui "$tmp/rich.scene"
opened && find_pid
goto_row run.speed Right Right Right Right Right
check "rich rail: 5 quick edits, the newest run makes the rail" \
	within 10 shows "run 6: making the rail table"
tm send-keys -t "$S" q q
check "rich rail: q q quits within 2 s" within $((2 * slow)) test -s "$d/rc"
check "rich rail: exit 0, terminal restored" restored 0
launch 80x24 "${utf8[@]}" -- tui "$tmp/rich.scene"
opened && find_pid && within 10 shows "run 1: making the rail table"
tm send-keys -t "$S" C-c
check "rich rail: Ctrl-C quits within 2 s" within $((2 * slow)) test -s "$d/rc"
check "rich rail: Ctrl-C, exit 130, terminal restored" restored 130
"$maglev" run "$tmp/rich.scene" >"$tmp/rich_run.out" 2>"$tmp/rich_run.err" &
rpid=$!
sleep 1 # in the synthesis, its handler in place (a background job starts with SIGINT ignored)
t0=${EPOCHREALTIME/./}
kill -INT "$rpid"
wait "$rpid"
rc=$?
ms=$(((${EPOCHREALTIME/./} - t0) / 1000))
check "maglev run, Ctrl-C in the rail synthesis: exit 130" test "$rc" -eq 130
check "maglev run, Ctrl-C in the rail synthesis: stopped in $ms ms (< $((2000 * slow)))" \
	test "$ms" -lt $((2000 * slow))
check "maglev run, Ctrl-C: says so" grep -Fq "interrupted at t = 0.0000 s" "$tmp/rich_run.err"

finish
