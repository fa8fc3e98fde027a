#!/usr/bin/env bash
# The explorer's views at 80x24 and 100x32 (issue 25): what does not fit says
# that it continues, names are whole, trains say their car in the plots and
# switch it without a rerun, continuous girders drawn as they are.  Each case
# drives `maglev tui` by a key script and asserts lines of the dumped text.
# usage: test_tui_views.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
export LC_ALL=C.UTF-8
unset NO_COLOR
hasre() { grep -Eq -- "$2" "$1"; } # dump matches the extended regex

tui() { # NAME [ARGS...] < script: the final screen in $tmp/NAME.txt
	local name=$1
	shift
	cat >"$tmp/$name.keys"
	"$maglev" tui "$@" --script "$tmp/$name.keys" --dump "$tmp/$name.txt" 2>"$tmp/$name.err"
	local rc=$?
	if [ $rc -ne 0 ]; then bad "$name: exit status $rc" "$tmp/$name.err"; fi
}

# --- the peak table's spans: 12 spans, 8 shown at 80x24, the rest said below, then above
tui peaks scenes/default.scene <<'EOF'
wait
key 2
wait
EOF
check_showing "peaks 80x24: the spans not shown are said (4 more spans: j or PgDn)" "$tmp/peaks.txt" \
	hasre "$tmp/peaks.txt" '^-- 4 more spans: j or PgDn --'
tui peaks_j scenes/default.scene <<'EOF'
wait
key 2
wait
key j
key j
EOF
check_showing "peaks 80x24, scrolled by 2: the 2 spans above said" "$tmp/peaks_j.txt" \
	hasre "$tmp/peaks_j.txt" '^-- 2 spans above: k or PgUp --'
check_showing "peaks 80x24, scrolled by 2: the 3 spans below said" "$tmp/peaks_j.txt" \
	hasre "$tmp/peaks_j.txt" '^-- 3 more spans: j or PgDn --'
check_showing "peaks 80x24, scrolled by 2: spans 3 to 9 shown, not 2 or 10" "$tmp/peaks_j.txt" \
	bash -c "grep -Eq '^3 +[0-9.]+ ' '$tmp/peaks_j.txt' && grep -Eq '^9 +[0-9.]+ ' '$tmp/peaks_j.txt' && ! grep -Eq '^(2|10) +[0-9.]+ ' '$tmp/peaks_j.txt'"
tui peaks_end scenes/default.scene <<'EOF'
wait
key 2
wait
key PgDn
EOF
check_showing "peaks 80x24, at the end: span 12 shown, nothing said below" "$tmp/peaks_end.txt" \
	bash -c "grep -Eq '^12 +[0-9.]+ ' '$tmp/peaks_end.txt' && ! grep -q 'more spans' '$tmp/peaks_end.txt'"

# --- the pole list of the modes view (6): longer than its rows at 80x24
tui poles scenes/default.scene <<'EOF'
wait
key 6
EOF
check_showing "modes 80x24: the poles not shown are said" "$tmp/poles.txt" \
	hasre "$tmp/poles.txt" ' -- [0-9]+ more lines: j or PgDn --$'
tui poles_end scenes/default.scene <<'EOF'
wait
key 6
key PgDn
EOF
check_showing "modes 80x24, at the end: the lines above said, none below" "$tmp/poles_end.txt" \
	bash -c "grep -Eq ' -- [0-9]+ lines above: k or PgUp --$' '$tmp/poles_end.txt' && ! grep -q 'more lines' '$tmp/poles_end.txt'"

# --- the parameter panel: names whole at 80 and 100 columns
for size in 80x24 100x32; do
	tui "names$size" scenes/default.scene --size "$size" <<'EOF'
wait
EOF
	check_showing "panel $size: support_stiffness and support_rotation whole" "$tmp/names$size.txt" \
		bash -c "grep -Eq '^ support_stiffness( |$)' '$tmp/names$size.txt' && grep -Eq '^ support_rotation( |$)' '$tmp/names$size.txt'"
	tui "coupler$size" scenes/default.scene --size "$size" <<'EOF'
wait
key /
type train.coupler_damping
key Enter
EOF
	check_showing "panel $size: coupler_stiffness and coupler_damping whole" "$tmp/coupler$size.txt" \
		bash -c "grep -Eq '^ coupler_stiffness ' '$tmp/coupler$size.txt' && grep -Eq '^>coupler_damping ' '$tmp/coupler$size.txt'"
done
# --- a train: the plots say their car; ] shows car 2 of the last run, no run again
tui train1 scenes/default.scene --set train.cars=3 <<'EOF'
wait
EOF
check_showing "train: each car's plot says car 1 in its title line" "$tmp/train1.txt" \
	hasre "$tmp/train1.txt" '│a_v \[m/s\^2\] car 1 '
check_showing "train, 80 columns: a span channel's title names no car (its peak the train's), its instant kept" \
	"$tmp/train1.txt" hasre "$tmp/train1.txt" '│a_deck \[m/s\^2\] peak -?[0-9.]+ at [0-9.]+ s,? span [0-9]+$'
tui train2 scenes/default.scene --set train.cars=3 <<'EOF'
wait
key ]
key ,
key ,
key ,
EOF
check_showing "train, ]: the plots' titles say car 2" "$tmp/train2.txt" \
	hasre "$tmp/train2.txt" '│a_v \[m/s\^2\] car 2 .* at [0-9.]+ s$'
check_showing "train, ]: no run started (the status is still run 1's)" "$tmp/train2.txt" \
	bash -c "grep -q '^run 1 completed' '$tmp/train2.txt' && ! grep -Eq '^run [2-9]' '$tmp/train2.txt'"
read -r shown at < <(sed -nE 's/.*│a_v \[m\/s\^2\] car 2 +([-0-9.e+]+) at ([0-9.]+) s$/\1 \2/p' "$tmp/train2.txt")
"$maglev" run scenes/default.scene --set train.cars=3 --csv "$tmp/train.csv" >/dev/null 2>&1
read -r want car1 < <(awk -F, -v t="${at:-nan}" 'NR == 1 { for (i = 1; i <= NF; i++) {
		if ($i ~ /^car2_body_acc /) c2 = i; if ($i ~ /^car1_body_acc /) c1 = i }; next }
	/^#/ { next } ($1 - t) ^ 2 < 1e-10 { printf "%.4g %.4g\n", $c2, $c1; exit }' "$tmp/train.csv")
check_showing "train, ]: a_v at the cursor ($shown at ${at:-?} s) is maglev run --csv's car2_body_acc (${want:-none}), not car 1's (${car1:-none})" \
	"$tmp/train2.txt" test -n "${want:-}" -a "${shown:-x}" = "${want:-y}" -a "${want:-}" != "${car1:-}"
# --- continuous girders: joints (a gap in the deck) only where girders meet, bearings by kind
py=/usr/bin/python3
[ -x "$py" ] || py=python3
tui cont1 scenes/default.scene <<'EOF'
wait
key 4
EOF
tui cont3 scenes/default.scene --set guideway.continuous=3 <<'EOF'
wait
key 4
EOF
# a dot column is 350 m / 159 = 2.2 m: 52.2 m is one column past support 2 (x = 50 m)
simple=$("$py" tests/tui_elev.py "$tmp/cont1.txt" dots 52.2)
over=$("$py" tests/tui_elev.py "$tmp/cont3.txt" dots 52.2)
joint=$("$py" tests/tui_elev.py "$tmp/cont3.txt" dots 77.2)
check_showing "elevation, simple spans: a joint at support 2 (no deck a column past it: $simple dots)" \
	"$tmp/cont1.txt" test "$simple" -eq 0
check_showing "elevation, 3 spans a girder: the deck runs on over support 2 ($over dots a column past it)" \
	"$tmp/cont3.txt" test "$over" -gt 0
check_showing "elevation, 3 spans a girder: a joint at support 3, where girders meet ($joint dots)" \
	"$tmp/cont3.txt" test "$joint" -eq 0
tui cont1_route scenes/default.scene <<'EOF'
wait
EOF
tui cont3_route scenes/default.scene --set guideway.continuous=3 <<'EOF'
wait
EOF
check_showing "route strip, simple spans: a joint at every support" "$tmp/cont1_route.txt" \
	hasre "$tmp/cont1_route.txt" '│route +┬──┬──┬─┬──┬──┬──┬─┬──┬──┬──┬─┬──'
check_showing "route strip, 3 spans a girder: joints at supports 0 3 6 9 12, crossed supports between" \
	"$tmp/cont3_route.txt" hasre "$tmp/cont3_route.txt" '│route +┬──┼──┼─┬──┼──┼──┬─┼──┼──┬──┼─┼──'
tui bearings scenes/default.scene --set guideway.continuous=4 \
	--set 'guideway.support_rotation=rigid,0,0,0,500MN*m/rad,0,0,0,rigid,0,0,0,rigid' <<'EOF'
wait
key 4
EOF
count() { grep -o "$2" "$1" | wc -l; }
# each glyph once more in the legend on the readout line (and ▲ in the key line's "▲ pier")
check_showing "elevation: bearings as they are: 3 clamped, 1 restrained, 9 pinned" "$tmp/bearings.txt" \
	test "$(count "$tmp/bearings.txt" █)" -eq 4 -a "$(count "$tmp/bearings.txt" ◆)" -eq 2 -a "$(count "$tmp/bearings.txt" ▲)" -eq 11
check_showing "elevation: the bearings drawn are named on the readout line" "$tmp/bearings.txt" \
	hasre "$tmp/bearings.txt" '^t .* keys \+ - , \. W ▲ pinned ◆ restrained █ clamped'
tui elastic scenes/default.scene --set guideway.support_stiffness=2000MN/m <<'EOF'
wait
key 4
EOF
check_showing "elevation: 13 elastic bearings (guideway.support_stiffness), named once" "$tmp/elastic.txt" \
	test "$(count "$tmp/elastic.txt" ≀)" -eq 14 -a "$(grep -c '≀ elastic' "$tmp/elastic.txt")" -eq 1

# --- the elevation's two scales: stated, fixed while the run plays
tui elev_play scenes/default.scene <<EOF
wait
key 4
key P
key r
sleep 1200
dump $tmp/elev_early.txt
wait
EOF
early=$(sed -n 4p "$tmp/elev_early.txt")
late=$(sed -n 4p "$tmp/elev_play.txt")
check_showing "elevation: the scales' line says mm a dot of the settled line and of the motion about it" \
	"$tmp/elev_play.txt" hasre "$tmp/elev_play.txt" '^1 dot: settled line 10 mm, motion about it 5 mm \(\+ -\)'
check_showing "elevation: the scales while it plays (t $(sed -nE 's/^t ([0-9.]+) s.*/\1/p' "$tmp/elev_early.txt") s) are the run's end's ($early)" \
	"$tmp/elev_early.txt" test -n "$early" -a "$early" = "$late" -a "$(grep -c '^t 2.925 s' "$tmp/elev_early.txt")" -eq 0
# --- the loop view (5): the margins in maglev bode's words, the locus's axes, ticks and legend
tui loop scenes/default.scene <<'EOF'
wait
key 5
wait
EOF
"$maglev" bode scenes/default.scene >"$tmp/bode.txt" 2>&1
check_showing "loop: magnet 1's gain margin as maglev bode says it (none: the phase never reaches -180 deg where |L| < 1)" \
	"$tmp/loop.txt" bash -c "grep -q 'gain margin   none: the phase never reaches -180 deg where |L| < 1' '$tmp/bode.txt' && grep -q '^stable; gain margin none: the phase never reaches -180 deg where |L| < 1' '$tmp/loop.txt'"
check_showing "loop: its lower margin as maglev bode says it (none: any smaller gain holds)" "$tmp/loop.txt" \
	hasre "$tmp/loop.txt" '^  lower margin none: any smaller gain holds; phase margin 97\.7 deg at 5\.52 Hz$'
check_showing "loop: every loop's gain margin as maglev bode says it (none: stable up to x1000)" \
	"$tmp/loop.txt" bash -c "grep -q 'gain margin   none: stable up to x1000' '$tmp/bode.txt' && grep -q '^every loop together: gain margin none: stable up to x1000' '$tmp/loop.txt'"
check_showing "loop: every loop's lower margin with its dB and what happens there, as maglev bode" \
	"$tmp/loop.txt" bash -c "grep -q 'lower margin  x0.003683 (-48.68 dB) at 0.2466 Hz' '$tmp/bode.txt' && grep -q '^  lower margin x0.003683 (-48.68 dB) at 0.2466 Hz: a pole pair oscillates there' '$tmp/loop.txt'"
check_showing "locus: both axes named in 1/s, the imaginary one in Hz too" "$tmp/loop.txt" \
	bash -c "grep -Eq ' Im 1/s .* Hz$' '$tmp/loop.txt' && grep -Eq ' Re 1/s +-?[0-9]' '$tmp/loop.txt'"
# each imaginary tick: w [1/s] on the left, w / 2 pi [Hz] on the right, to the 2 digits shown
ticks=$(sed -nE 's/.* (-?[0-9.]+) +[^ ]*(┼|·) +(-?[0-9.]+)$/\1 \3/p; s/.* (-?[0-9.]+) [^0-9]*┼ +(-?[0-9.]+)$/\1 \2/p' "$tmp/loop.txt" | sort -u)
check_showing "locus: the imaginary axis's ticks agree in 1/s and Hz ($(echo $ticks | tr '\n' ' '))" "$tmp/loop.txt" \
	awk -v t="$ticks" 'BEGIN { n = split(t, a, /[ \n]/); if (n < 4) exit 1
		for (i = 1; i < n; i += 2) { w = a[i]; f = a[i + 1]; e = w / (2 * 3.14159265) - f
			if (e * e > (0.05 * (f < 0 ? -f : f) + 0.05) ^ 2) exit 1 }; exit 0 }'
check_showing "locus: the real axis has ticks between its ends (-100, 0)" "$tmp/loop.txt" \
	hasre "$tmp/loop.txt" 'Re 1/s +-100 +0$'
check_showing "locus: the nominal poles in a glyph of their own, named in a legend" "$tmp/loop.txt" \
	bash -c "test \$(grep -o '●' '$tmp/loop.txt' | wc -l) -ge 5 && grep -q '● nominal (x1)  ⠂ x0.01..100' '$tmp/loop.txt'"
finish
