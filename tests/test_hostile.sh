#!/usr/bin/env bash
# Hostile values that parse (docs/model.md sec. 12): each either runs
# to a reported outcome or is refused up front with the key and the reason;
# never a hang (every command runs under a hard time limit), a NaN in the
# output, or memory beyond the 1 GiB limit (checked against the process's
# peak resident set where /proc gives it).
# usage: tests/test_hostile.sh path/to/maglev
set -u
maglev=$(realpath "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
on_fail() { echo "--- stdout:"; head -c 2000 "$tmp/out"; echo "--- stderr:"; head -c 2000 "$tmp/err"; }

scene=scenes/default.scene
# Under the sanitizers the solver is several times slower; the limit is for hangs, not speed.
limit=120

# run WANT_EXIT PATTERN SETS...: maglev run with the --set overrides; the exit
# code is WANT_EXIT, stdout+stderr match PATTERN (grep -E), no "nan" or "inf"
# appears, and the peak memory stays below the limit.
run() {
	local want=$1 pattern=$2
	shift 2
	local sets=()
	for s in "$@"; do sets+=(--set "$s"); done
	timeout -s KILL "$limit" "$maglev" run "$scene" "${sets[@]}" --json "$tmp/run.json" \
		>"$tmp/out" 2>"$tmp/err"
	local rc=$?
	if [ "$rc" -ne "$want" ]; then
		echo "  exit $rc, wanted $want"
		return 1
	fi
	cat "$tmp/out" "$tmp/err" | grep -Eq -- "$pattern" || { echo "  no '$pattern'"; return 1; }
	if cat "$tmp/out" "$tmp/err" | grep -Eiqw 'nan|-?inf'; then
		echo "  a NaN or inf was printed"
		return 1
	fi
	return 0
}

# refused WANT_KEY PATTERN SETS...: refused with exit 2 before running, naming the key
refused() {
	local key=$1 pattern=$2
	shift 2
	run 2 "$key: .*$pattern" "$@"
}

check "10,000 spans: refused, the range is [1, 200]" \
	refused guideway.spans "must be <= 200" guideway.spans=10000
check "200 modes on 12 spans: runs to the end" \
	run 0 "completed" guideway.modes=200
check "1 ns step: refused, 2.9e9 steps" \
	refused run.dt "2.92e\\+09 steps" "run.dt=1 ns"
check "10 s step: refused, the range ends at 100 ms" \
	refused run.dt "must be <= 100 ms" "run.dt=10 s"
check "3,000 km/h: refused, the range ends at 1080 km/h" \
	refused run.speed "must be <= 1080 km/h" "run.speed=3000 km/h"
check "a 1 um gap: runs and reports where it diverged (pole 4.4e3 1/s beyond the flux loop)" \
	run 4 "DIVERGED at t = .* s, x = .* m, span [0-9]+: .*magnet [0-9]+" "vehicle.gap=1 um"
check "settlement 10x the gap (150 mm under 15 mm): the gap loop follows, completes" \
	run 0 "completed" "settlement.max=150 mm"
check "zero damping everywhere (girder, suspension): completes" \
	run 0 "completed" guideway.damping=0 vehicle.susp_damping=0
check "zero damping ratio for the auto gap-rate gain: refused with the reason" \
	refused controller.heave_damping "must be > 0" controller.heave_damping=0
check "a 200 m car on one 25 m span: completes" \
	run 0 "completed" guideway.spans=1 "vehicle.length=200 m" settlement.profile=none
check "a 200 m car over a 100 mm bowl: the rigid frame cannot follow, contact reported" \
	run 3 "CONTACT: magnet [0-9]+ touched the rail at t = .* s, x = .* m, span [0-9]+" "vehicle.length=200 m"
check "1 GiB: a 1.25 mm rail table over 100 km is refused (1.22 GiB)" \
	refused irregularity.wavelength_min "1.22 GiB" guideway.spans=200 "guideway.span_length=500 m" \
	"irregularity.wavelength_min=0.02 m"
check "10 min: 100,000 waves on a 3 mm rail table is refused (synthesis time)" \
	refused irregularity.waves "would take about" guideway.spans=200 "guideway.span_length=500 m" \
	irregularity.waves=100000 "irregularity.wavelength_min=0.05 m"
check "10 min: 64 magnets x 200 modes x 200 spans at 10 km/h is refused, blamed on the magnets and modes" \
	refused vehicle.magnets "would take about .*64 magnets \\(train.cars 1 x vehicle.magnets 64\\) on girders of 200 modes \\(guideway.modes 200 x guideway.continuous 1\\) take most: .*run.dt" \
	vehicle.magnets=64 guideway.modes=200 guideway.spans=200 "run.speed=10 km/h"
# a run too long for its train is blamed on the keys that make it long, not on run.dt
check "10 min: 4 cars of 64 magnets over 100 spans at 10 km/h: blamed on train.cars and vehicle.magnets, not run.dt" \
	refused train.cars "would take about .*256 magnets \\(train.cars 4 x vehicle.magnets 64\\) solved together" \
	train.cars=4 vehicle.magnets=64 guideway.modes=1 guideway.spans=100 "run.speed=10 km/h"
check "16 cars of 64 magnets: the first (and only) message is the train's size, not run.dt's time" bash -c \
	"'$maglev' run '$scene' --set train.cars=16 --set vehicle.magnets=64 >/dev/null 2>'$tmp/err'; [ \$? -eq 2 ] && \
	head -1 '$tmp/err' | grep -q 'train.cars: 16 cars of 64 magnets are 1024 magnets, more than 256' && \
	! grep -q 'run.dt\|would take' '$tmp/err'"
check "t_end = 1e5 s: refused, the steps or the record would not fit" \
	run 2 "run\\.(dt|t_end): " run.t_end=1e5
check "t_end past the route (6 s, the route takes 2.9 s): completes" \
	run 0 "completed" run.t_end=6
check "one iteration allowed: diverged, with time, place, magnet and iterations" \
	run 4 "DIVERGED at t = 0.0010 s, x = 0.111 m, span 1: .* in 1 iterations" run.max_iter=1
check "the JSON of a diverged run is valid and says so" \
	python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["result"]; sys.exit(r["outcome"] != "diverged")' "$tmp/run.json"

# a physical failure is a result: the outputs up to that instant are whole
csv_whole() { # every row has the header's number of fields; prints the last t
	awk -F, '/^#/ {next} !n {n = NF; next} NF != n {bad = 1} {t = $1} END {if (bad || !n) exit 1; print t}' "$1"
}
timeout -s KILL "$limit" "$maglev" run scenes/yau2009-mg1.scene --csv "$tmp/c.csv" --json "$tmp/c.json" -q \
	>"$tmp/out" 2>"$tmp/err"
rc=$?
check "contact (the paper's MG-1): exit 3, magnet, time, place and span said" \
	bash -c "[ $rc -eq 3 ] && grep -Eq 'CONTACT: magnet 1 touched the rail at t = 0.38[0-9]+ s, x = 42.[0-9]+ m, span 2' '$tmp/err'"
check "contact: the CSV is whole and ends at the contact step (t = 0.385 s)" \
	bash -c "t=\$($(declare -f csv_whole); csv_whole '$tmp/c.csv') && awk -v t=\$t 'BEGIN {exit !(t > 0.384 && t < 0.387)}'"
check "contact: the JSON is valid and gives magnet 1, span 2" \
	python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["result"]; sys.exit(not (r["outcome"] == "contact" and r["magnet"] == 1 and r["span"] == 2))' "$tmp/c.json"
timeout -s KILL "$limit" "$maglev" run "$scene" --set "vehicle.gap=1 um" --csv "$tmp/d.csv" -q >"$tmp/out" 2>"$tmp/err"
check "diverged: the CSV is whole, with the rest state and no row of the failed step" \
	bash -c "t=\$($(declare -f csv_whole); csv_whole '$tmp/d.csv') && awk -v t=\$t 'BEGIN {exit !(t == 0)}'"

# a sweep writing its rows to a full stdout
check "a sweep's rows to a full stdout: exit 1, said so" bash -c \
	"'$maglev' sweep '$scene' --set guideway.spans=1 --speed 300:400:100 -q >/dev/full 2>'$tmp/err'; \
	[ \$? -eq 1 ] && grep -q 'standard output: write failed' '$tmp/err'"
check "--csv x --json ./x (not there yet): refused, exit 2" bash -c \
	"cd '$tmp' && ! '$maglev' run '$PWD/$scene' -q --csv same --json ./same 2>'$tmp/err' && grep -q 'both name same' '$tmp/err' && [ ! -e same ]"
interrupt HUP "[ -n \"\$(find '$tmp' -name 'hup.csv.tmp.*')\" ]" 0 \
	"$maglev" run "$scene" --set run.dt=0.01ms --csv "$tmp/hup.csv" -q
check "SIGHUP (an ssh drop) of a run: exit 130, no CSV, no temporary file" bash -c \
	"[ $rc -eq 130 ] && ! test -e '$tmp/hup.csv' && test -z \"\$(find '$tmp' -name 'hup.csv.tmp.*')\""
"$maglev" sweep "$scene" --set guideway.spans=1 --speed 300:500:100 --shard 1/2 --csv "$tmp/s1.csv" -q
"$maglev" sweep "$scene" --set guideway.spans=1 --speed 300:500:100 --shard 2/2 --csv "$tmp/s2.csv" -q
sed '3 s/$/,junk/' "$tmp/s2.csv" >"$tmp/s2bad.csv" # the first row (line 2: the sweep's identity)
check "merge of a shard with a corrupt row: refused with file and line, exit 2" bash -c \
	"! '$maglev' merge '$tmp/m.csv' '$tmp/s1.csv' '$tmp/s2bad.csv' 2>'$tmp/err' && grep -q 's2bad.csv:[0-9]*: not a whole row' '$tmp/err' && [ ! -e '$tmp/m.csv' ]"
cp "$scene" "$tmp/t.scene"
check "tune --write with --set: refused (the overrides would not be saved), scene untouched" bash -c \
	"! '$maglev' tune '$tmp/t.scene' --set vehicle.gap=30mm --write 2>/dev/null && cmp -s '$scene' '$tmp/t.scene'"
check "a tiny t_end: one step, said and run alike" bash -c \
	"'$maglev' run '$scene' --set run.t_end=1e-300 | grep -q '1 steps, ' && '$maglev' run '$scene' --set run.t_end=1e-300 | grep -q 'completed: 1 steps'"
if "$maglev" render 2>&1 | grep -q "this build has no renderer"; then
	skip "render frame limit (no renderer)"
else
	check "render of 2.9e9 frames (--fps 1000 --slowmo 1e6): refused before drawing, exit 2" \
		exit_code 2 "$maglev" render "$scene" --out "$tmp" --fps 1000 --slowmo 1e6
	"$maglev" sweep scenes/yau2009-mg1.scene --speed 300:400:100 --csv "$tmp/contact.csv" -q
	check "plot of a sweep whose every run ended in contact: refused, exit 2, no figure" bash -c \
		"! '$maglev' plot '$tmp/contact.csv' --out '$tmp/contact.png' 2>'$tmp/err' && grep -q 'no run completed' '$tmp/err' && [ ! -e '$tmp/contact.png' ]"
	"$maglev" sweep "$scene" --set vehicle.gap=6mm --speed 300:700:100 --csv "$tmp/mixed.csv" -q # 2 complete, 3 touch
	check "plot of a sweep with early-ended runs: drawn without them, and says how many" bash -c \
		"'$maglev' plot '$tmp/mixed.csv' --out '$tmp/mixed.png' 2>'$tmp/err' && grep -q '3 of 5 runs ended early' '$tmp/err'"
fi

# memory: the 1 GiB limit is enforced by refusing; a big accepted table stays below it
# (not under AddressSanitizer, whose shadow memory and quarantine are not ours)
if [ -r /proc/self/status ] && ! ldd "$maglev" 2>/dev/null | grep -q libasan; then
	peak_kb() { # runs the command, prints its peak resident set in kB
		if [ -x /usr/bin/time ]; then # GNU time: the kernel's maximum, read at the exit
			timeout -s KILL "$limit" /usr/bin/time -f %M -o "$tmp/rss" "$@" >/dev/null 2>&1
			cat "$tmp/rss"
			return
		fi
		# else VmHWM polled: its last reading before the exit (may miss the very end)
		"$@" >/dev/null 2>&1 3>&- &
		local pid=$! hwm=0 now
		# (its output, and the TAP stream on fd 3, away from the test's, or meson would wait
		# for the sleep)
		(sleep "$limit"; kill -9 "$pid") >/dev/null 2>&1 3>&- &
		local watchdog=$!
		while kill -0 "$pid" 2>/dev/null; do
			now=$(awk '/VmHWM/ {print $2}' "/proc/$pid/status" 2>/dev/null)
			[ -n "$now" ] && hwm=$now
			sleep 0.05
		done
		wait "$pid"
		kill "$watchdog" 2>/dev/null
		echo "$hwm"
	}
	kb=$(peak_kb "$maglev" run "$scene" --set guideway.spans=200 \
		--set "guideway.span_length=250 m" --set "irregularity.wavelength_min=0.1 m" \
		--set irregularity.waves=64 --set run.speed=1000km/h --set guideway.modes=0 \
		--set run.dt=0.07ms --set run.t_end=1s --quiet) # 5.1 steps a 0.1 m wave (M-4.5)
	# 50 km at 6.25 mm: 8e6 nodes, 128 MB of table
	check "a 128 MB rail table: peak resident set ${kb} kB, above 128 MB, below 1 GiB" \
		test "${kb:-0}" -gt 125000 -a "${kb:-0}" -lt 1048576
fi
finish
