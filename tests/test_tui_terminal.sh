#!/usr/bin/env bash
# The explorer in a real terminal (tmux): `maglev` alone opens it, keys are
# answered, a resize redraws, idle costs no CPU, and q, Ctrl-C and SIGTERM
# all give the terminal back as it was.  Skipped as a whole ("1..0 # SKIP") without tmux.
# usage: test_tui_terminal.sh MAGLEV   (run from the project root)
set -u
maglev=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
command -v tmux >/dev/null || { echo "1..0 # SKIP no tmux"; exit 0; }
tmp=$(mktemp -d)
trap 'tm kill-server 2>/dev/null; rm -rf "$tmp" "${TMUX_TMPDIR:-/tmp}/tmux-$(id -u)/$sock"' EXIT
. "$(dirname "$0")/lib.sh"
S=t
tmux_session maglev-test
on_fail() { screen | sed 's/^/    | /'; }
# up to 5 s for the pane to show a text (title_is, restored: tests/lib.sh)
pane_shows() { within 5 shows "$1"; }

# start NAME: the explorer in a fresh 80x24 session; the shell records the tty state
# around it and the exit status
start() {
	tm kill-server 2>/dev/null
	rm -f "$tmp/before" "$tmp/after" "$tmp/rc"
	# a server that has just been killed may still refuse the new one for a moment
	for _ in $(seq 10); do
		tm new-session -d -s t -x 80 -y 24 -c "$PWD" \
			"stty -g >'$tmp/before'; env TERM=xterm-256color LC_ALL=C.UTF-8 '$maglev'; echo \$? >'$tmp/rc'; stty -g >'$tmp/after'; echo SHELL-AGAIN; sleep 60" \
			2>/dev/null && break
		sleep 0.2
	done
	pane_shows "1 run 2 peaks"
}

check "maglev alone in a terminal opens the explorer on the default scene" start
check "the first run completes" pane_shows "run 1 completed: 2925 steps"
check "the stability line" pane_shows "stable: slowest pole (flux/integrator)"

pid=$(tm list-panes -t t -F '#{pane_pid}')
mpid=$(pgrep -P "$pid" -f maglev | head -1)
ticks() { awk '{ print $14 + $15 }' "/proc/$mpid/stat"; }
if [ -n "$mpid" ] && [ -r "/proc/$mpid/stat" ]; then
	t0=$(ticks)
	sleep 2
	t1=$(ticks)
	check "idle: no CPU used in 2 s (got $((t1 - t0)) ticks)" test $((t1 - t0)) -le 1
else
	skip "idle CPU: the explorer's process or its /proc/PID/stat not found"
fi

tm send-keys -t t / && tm send-keys -t t -l "run.speed" && tm send-keys -t t Enter Right
check "a key is answered: Right steps the speed" pane_shows "run.speed = 410 km/h (was 400 km/h)"
check "and runs again" pane_shows "run 2 completed"

tm resize-window -t t -x 200 -y 72
check "resize to 200x72: the title reaches the new edge" title_is '^ maglev .{150,}\? help ?$'
check "resize: the taller panel shows every section" pane_shows "[run]"
tm resize-window -t t -x 80 -y 24
check "resize back to 80x24" title_is '^ maglev .{50,66}\? help ?$'

tm send-keys -t t q
check "q with unsaved edits asks first" pane_shows "unsaved edits: q again quits without them"
tm send-keys -t t q
check "q again: exit 0, terminal restored" restored 0

start
tm send-keys -t t C-c
check "Ctrl-C: exit 130 (128 + SIGINT), terminal restored" restored 130

start
pid=$(tm list-panes -t t -F '#{pane_pid}')
mpid=$(pgrep -P "$pid" -f maglev | head -1)
kill -TERM "$mpid"
check "SIGTERM: exit 143 (128 + SIGTERM), terminal restored" restored 143

finish
