#!/usr/bin/env bash
# The figures bode and modes build themselves, read back from what they say they drew:
# bode's 0 dB and -180 deg lines, its crossovers and margins labelled with the values it
# prints; modes' small multiples, a panel a shape titled with the mode and the f_n of its
# table.  usage: test_figure_cmds.sh MAGLEV   (run from the project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
cp scenes/default.scene "$tmp/d.scene"

# bode, the default: the phase margin 97.65 deg at 5.519 Hz, no gain margin
check "bode --out: exit 0" exit_code 0 "$maglev" bode "$tmp/d.scene" --out "$tmp/b.png"
cp "$tmp/out" "$tmp/b.txt"
check "  the 0 dB line across the gain panel" grep -qx "  line across panel 1 at 0: 0 dB" "$tmp/b.txt"
check "  the -180 deg line across the phase panel" grep -qx "  line across panel 2 at -180: -180 deg" "$tmp/b.txt"
pm=$(sed -n 's/^  phase margin  \([0-9.]*\) deg at \([0-9.]*\) Hz.*/\1 \2/p' "$tmp/b.txt" | head -1)
set -- $pm
check "  the printed phase margin ($1 deg at $2 Hz) is the labelled mark on the phase panel" \
	grep -qx "  mark on panel 2 at x = $2: phase margin $1 deg" "$tmp/b.txt"
check "  and its crossover: a line at $2 Hz labelled" grep -qx "  line at x = $2: |L| = 1 at $2 Hz" "$tmp/b.txt"
check "  and a ring on the 0 dB line there" grep -qx "  mark on panel 1 at x = $2" "$tmp/b.txt"
check "  |L| crosses 1 twice: the other crossing marked too (2.277 Hz)" grep -qx "  mark on panel 1 at x = 2.277" "$tmp/b.txt"
check "  no gain margin: none said under the axes, none marked" bash -c \
	"grep -qx '  note: phase margin $1 deg at $2 Hz; gain margin none; lower margin none' '$tmp/b.txt' && ! grep -q 'mark.*gain margin' '$tmp/b.txt'"
check "  every mark drawn" bash -c "! grep -q 'not drawn' '$tmp/b.txt'"

# a loop with a gain margin (a_d 0.1 s/m): x5.206 (+14.33 dB) at 10.77 Hz
check "bode, a_d 0.1 s/m: exit 0" exit_code 0 "$maglev" bode "$tmp/d.scene" --set controller.rate_gain=0.1 --out "$tmp/g.svg"
cp "$tmp/out" "$tmp/g.txt"
gm=$(sed -n 's/^  gain margin   x\([0-9.]*\) (\([-+0-9.]*\) dB) at \([0-9.]*\) Hz.*/\1 \2 \3/p' "$tmp/g.txt" | head -1)
set -- $gm
check "  the printed gain margin (x$1, $2 dB at $3 Hz) is the labelled mark on the gain panel" \
	grep -qx "  mark on panel 1 at x = $3: gain margin x$1 ($2 dB)" "$tmp/g.txt"
check "  its phase crossover: a ring on the -180 deg line and a labelled line" bash -c \
	"grep -qx '  mark on panel 2 at x = $3' '$tmp/g.txt' && grep -qx '  line at x = $3: -180 deg at $3 Hz' '$tmp/g.txt'"

# modes: six panels, each titled with its mode and the f_n of the table
check "modes --out: exit 0" exit_code 0 "$maglev" modes "$tmp/d.scene" --out "$tmp/m.png"
cp "$tmp/out" "$tmp/m.txt"
check "  six shapes in six panels" grep -q "^$tmp/m.png: 6 series in 6 panels" "$tmp/m.txt"
titled=0
for n in 1 2 3 4 5 6; do
	f=$(awk -v n=$n '$1 == n && NF >= 3 && $2 ~ /^[0-9.]+$/ { printf "%.4g", $2; exit }' "$tmp/m.txt")
	grep -q "^  panel $n: shape \[1\], titled \"mode $n: f_n = $f Hz" "$tmp/m.txt" && titled=$((titled + 1))
done
check "  each panel titled with its mode number and the table's f_n ($titled of 6)" test "$titled" = 6
check "  every title drawn" bash -c "! grep -q 'not drawn' '$tmp/m.txt'"
check "modes of girders of 3 spans: their two inner supports drawn" bash -c \
	"'$maglev' modes '$tmp/d.scene' --set guideway.continuous=3 --out '$tmp/m3.pdf' | grep -c '^  line at x = \(25\|50\)$' | grep -qx 2"
finish
