#!/usr/bin/env bash
# maglev plot as an author meets it: each figure's structure read back from what
# the program says it drew and from the file itself (the SVG as XML, one path per curve;
# the PDF's page), against the CSV's data.  usage: test_figure_cli.sh MAGLEV (project root)
set -u
maglev=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/lib.sh"
py=/usr/bin/python3
[ -x "$py" ] || py=python3

"$maglev" run scenes/default.scene --csv "$tmp/run.csv" -q
"$maglev" sweep scenes/default.scene --speed 100:700:50 -q --csv "$tmp/sweep.csv"
"$maglev" sweep scenes/default.scene --over run.speed=100:700:20km/h --over vehicle.gap=10:14:2mm \
	-q --csv "$tmp/two.csv"

# mixed units never share an axis: one panel per unit, each labelled with quantity and unit
check "run: acceleration and a gap: two panels" exit_code 0 \
	"$maglev" plot "$tmp/run.csv" --y body_acc,frame_acc,gap_1 --out "$tmp/mixed.png"
cp "$tmp/out" "$tmp/mixed.txt"
check "  said: 3 series in 2 panels" grep -q "3 series in 2 panels" "$tmp/mixed.txt"
check "  panel 1: both accelerations, in m/s^2, named as the channel table names them" \
	grep -q "panel 1: acceleration \[m/s^2\]: car body acceleration; frame acceleration$" "$tmp/mixed.txt"
check "  panel 2: the gap in mm (the explorer's unit), never 'value'" \
	grep -q "panel 2: gap of magnet 1 \[mm\]: gap of magnet 1$" "$tmp/mixed.txt"
check "  no axis labelled 'value'" bash -c "! grep -q 'value' '$tmp/mixed.txt'"

# the title follows --x
"$maglev" plot "$tmp/run.csv" --x x_front --y body_acc --out "$tmp/x.png" >"$tmp/x.txt"
check "--x x_front: the title says against the position, not time history" \
	grep -q "title: default: against train front position" "$tmp/x.txt"
# the default title names the scene the CSV says it ran and the keys set, not the file
"$maglev" run scenes/default.scene --set run.speed=300km/h --set vehicle.gap=20mm --csv "$tmp/set.csv" -q
check "default title: the scene and the --set keys of the run" bash -c \
	"'$maglev' plot '$tmp/set.csv' --y body_acc --out '$tmp/set.png' | grep -qx '  title: default, run.speed=300km/h, vehicle.gap=20mm: time history'"
check "default title of a CSV that names no scene: its file name" bash -c \
	"grep -v '^#' '$tmp/set.csv' >'$tmp/bare.csv' && '$maglev' plot '$tmp/bare.csv' --y body_acc --out '$tmp/bare.png' | grep -qx '  title: bare.csv: time history'"
check "--x x_front: x labelled with its quantity and unit" grep -q "x: train front position \[m\]" "$tmp/x.txt"

# SVG: parses as XML; one path per curve, whose points are the CSV's rows
"$maglev" plot "$tmp/run.csv" --y body_acc,frame_acc --out "$tmp/f.svg" >/dev/null
rows=$(($(grep -cv '^#' "$tmp/run.csv") - 1))
if "$py" -c 'import xml.etree.ElementTree' 2>/dev/null; then
	curves=$("$py" - "$tmp/f.svg" "$rows" <<'PY'
import re, sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
rows = int(sys.argv[2])
# a curve: one stroked path through the rows (M, then a segment a row; cairo drops the
# points that fall on the segment before, so at least half of them); markers and the
# legend's samples are short paths.  Each curve its own colour.
colours = set()
n = 0
for e in root.iter():
    if e.tag.endswith('path'):
        d, style = e.get('d', ''), e.get('style', '')
        if d.count('M') == 1 and rows // 2 <= d.count('L') <= rows - 1 and 'fill:none' in style:
            n += 1
            colours.add(re.search(r'stroke:(rgb\([^)]*\))', style).group(1))
print(n if len(colours) == n else -1)
PY
)
	check "SVG: valid XML with one path per curve (2 curves of $rows points: $curves)" test "$curves" = 2
	# a dense time history: its curves solid, told apart by colour, no markers; a sweep of
	# few points: markers, solid lines while the colours last
	style_of() { # SVG ROWS: "DASHED MARKERS": curves dashed, short closed paths (markers)
		"$py" - "$1" "$2" <<'PY'
import sys, xml.etree.ElementTree as ET
rows, dashed, marks = int(sys.argv[2]), 0, 0
for e in ET.parse(sys.argv[1]).getroot().iter():
    if e.tag.endswith('path'):
        d, st = e.get('d', ''), e.get('style', '')
        if d.count('M') == 1 and rows // 2 <= d.count('L') <= rows - 1 and 'fill:none' in st:
            dashed += 'stroke-dasharray' in st
        elif 'fill:rgb(100%,100%,100%);fill-opacity:1;' in st:  # white inside: a marker
            marks += 1
print(dashed, marks)
PY
	}
	check "SVG: a dense time history (2 curves of $rows points) is solid, no markers" \
		test "$(style_of "$tmp/f.svg" "$rows")" = "0 0"
	# two columns no criterion judges share a panel (a judged one has its own: M-9.9)
	"$maglev" plot "$tmp/sweep.csv" --y frame_acc,point_acc --out "$tmp/sw.svg" >/dev/null
	srows=$(($(grep -cv '^#' "$tmp/sweep.csv") - 1))
	read -r sd sm <<<"$(style_of "$tmp/sw.svg" "$srows")"
	check "SVG: a sweep of $srows points has solid curves and markers ($sd dashed, $sm marker paths)" \
		test "$sd" = 0 -a "${sm:-0}" -gt 0
else
	skip "SVG read as XML (no python3)"
fi
# PDF: the page asked
check "PDF: --size 720x450 is a 720 x 450 pt page" bash -c \
	"'$maglev' plot '$tmp/run.csv' --out '$tmp/f.pdf' --size 720x450 >/dev/null && head -c 5 '$tmp/f.pdf' | grep -q '%PDF-' && grep -aq '/MediaBox \[ 0 0 720 450 \]' '$tmp/f.pdf'"
check "an unknown extension: refused, exit 2, says the formats" bash -c \
	"'$maglev' plot '$tmp/run.csv' --out '$tmp/f.jpg' 2>'$tmp/err'; [ \$? -eq 2 ] && grep -q '.png, .svg or .pdf' '$tmp/err' && [ ! -e '$tmp/f.jpg' ]"

# a sweep: speeds in km/h, reference lines lettered, signed where the sign means something
"$maglev" plot "$tmp/sweep.csv" --y body_acc,deck_acc --out "$tmp/s.png" >"$tmp/s.txt"
check "sweep: x is the speed in km/h" grep -q "x: speed \[km/h\]" "$tmp/s.txt"
check "sweep: peaks taken by magnitude drawn as magnitudes, said on the axis" \
	grep -q "panel 1: car body acceleration, peak, magnitude \[m/s^2\]" "$tmp/s.txt"
check "sweep: each judged result on its own panel, its limit there (not across another's)" \
	bash -c "grep -q 'panel 2: deck acceleration, largest span (EN 1990 band), magnitude \[m/s^2\]' '$tmp/s.txt' && grep -q 'limit 5 m/s^2: deck_acc (panel 2); limit 1.3 m/s^2: body_acc (panel 1)' '$tmp/s.txt'"
"$maglev" plot "$tmp/sweep.csv" --y body_acc,frame_acc --out "$tmp/bf.png" >"$tmp/bf.txt"
check "sweep: a column no criterion judges (frame_acc) does not join a judged one's panel, under its limit" \
	bash -c "grep -q 'panel 2: frame acceleration, peak, magnitude' '$tmp/bf.txt' && grep -q 'limits: limit 1.3 m/s^2: body_acc (panel 1);' '$tmp/bf.txt'"
"$maglev" plot "$tmp/sweep.csv" --y deck_acc --signed --out "$tmp/signed.png" >"$tmp/signed.txt"
check "--signed: the deck's peaks with their signs, said on the axis" \
	grep -q "panel 1: deck acceleration, largest span (EN 1990 band), signed \[m/s^2\]" "$tmp/signed.txt"
check "sweep: names a reader knows, no CSV names, no stray |" \
	bash -c "grep -q 'deck acceleration, largest span (EN 1990 band)' '$tmp/s.txt' && ! grep -q '|' '$tmp/s.txt'"
check "sweep: every reference line labelled, none over another" \
	grep -Eq "reference lines: ([0-9]+) \(\1 labelled, none over another\); reference speeds: S span f1 6.48 Hz, D magnets f3 \(deck\) 58.3 Hz, FH frame heave 4.96 Hz, FP frame pitch 5.19 Hz" "$tmp/s.txt"
"$maglev" plot "$tmp/run.csv" --y body_acc --abs --out "$tmp/abs.png" >"$tmp/abs.txt"
check "--abs on a run: the magnitudes, said on the axis" \
	grep -q "panel 1: car body acceleration, magnitude \[m/s^2\]" "$tmp/abs.txt"
"$maglev" plot "$tmp/sweep.csv" --y gap_min --abs --out "$tmp/absgap.png" >"$tmp/absgap.txt"
check "--abs where nothing is negative: not said (the smallest gap)" \
	grep -q "panel 1: smallest gap \[mm\]" "$tmp/absgap.txt"

# a sweep of two keys plots without re-running: 4 gaps x speeds
check "two keys: drawn (one curve per gap)" exit_code 0 "$maglev" plot "$tmp/two.csv" --y body_acc --out "$tmp/two.png"
check "  3 curves, named by the gap in mm" grep -q "1 panel" "$tmp/out"
check "  legend: vehicle.gap = 10 mm; 12 mm; 14 mm" \
	grep -Eq "vehicle.gap = 10 mm; vehicle.gap = 12 mm[^;]*; vehicle.gap = 14 mm" "$tmp/out"
# a_v hardly depends on the nominal gap (the gains follow it, M-5.3): curves that are one
# at any printed size are said so, against the first of them
check "  curves within 0.1 % of one another said so" \
	grep -q "vehicle.gap = 12 mm (within 0.1 % of vehicle.gap = 10 mm)" "$tmp/out"
check "two keys, --x the gap: one curve per speed, on a colour bar (31 speeds)" exit_code 0 \
	"$maglev" plot "$tmp/two.csv" --x vehicle.gap --y body_acc,gap_min --out "$tmp/two2.png"
check "  62 series in 2 panels, a colour bar of the speed" \
	bash -c "grep -q '62 series in 2 panels' '$tmp/out' && grep -q 'colour bar: speed \[km/h\]' '$tmp/out'"

# identical curves are said so (the legend and the summary)
awk -F, 'BEGIN { OFS = "," } NR == 1 { print $0, "copy [m/s^2]"; next } /^#/ { print; next } { print $0, $5 }' \
	"$tmp/run.csv" >"$tmp/copy.csv"
"$maglev" plot "$tmp/copy.csv" --y body_acc,copy --labels "MG-1, flux-gap;MG-2, flux-gap" \
	--out "$tmp/copy.png" >"$tmp/copy.txt"
check "identical curves: the second said identical to the first" \
	grep -q "MG-1, flux-gap; MG-2, flux-gap (identical to MG-1, flux-gap)" "$tmp/copy.txt"

# a cell that is not a number leaves a gap in its curve, not a straight line over it
awk -F, 'BEGIN { OFS = "," } NR > 1 && NR <= 21 && !/^#/ { $5 = "" } { print }' "$tmp/run.csv" >"$tmp/hole.csv"
"$maglev" plot "$tmp/hole.csv" --y body_acc --out "$tmp/hole.svg" >/dev/null 2>"$tmp/hole.err"
check "empty cells: said how many were left out" grep -q "20 of 2926 cells of 'body_acc" "$tmp/hole.err"
if "$py" -c 'import xml.etree.ElementTree' 2>/dev/null; then
	check "empty cells: the curve starts after them (one path, not joined over the hole)" \
		"$py" -c "
import sys, xml.etree.ElementTree as ET
ps = [e.get('d', '') for e in ET.parse('$tmp/hole.svg').getroot().iter() if e.tag.endswith('path') and e.get('d', '').count('L') > 1000]
sys.exit(0 if len(ps) == 1 else 1)"
fi
mid=$((rows / 2))
awk -F, -v m=$mid 'BEGIN { OFS = "," } NR >= m && NR < m + 20 && !/^#/ { $5 = "" } { print }' "$tmp/run.csv" >"$tmp/hole2.csv"
"$maglev" plot "$tmp/hole2.csv" --y body_acc --out "$tmp/hole2.svg" >/dev/null 2>&1
if "$py" -c 'import xml.etree.ElementTree' 2>/dev/null; then
	check "a hole mid-curve: the curve in two pieces (two M in its path)" \
		"$py" -c "
import sys, xml.etree.ElementTree as ET
ps = [e.get('d', '') for e in ET.parse('$tmp/hole2.svg').getroot().iter() if e.tag.endswith('path') and e.get('d', '').count('L') > 1000]
sys.exit(0 if len(ps) == 1 and ps[0].count('M') == 2 else 1)"
fi

# --labels: one name for each --y column; on a two-key sweep it heads each column's curves
check "--labels: three names for one column: refused, exit 2" bash -c \
	"'$maglev' plot '$tmp/run.csv' --y body_acc --labels 'a;b;c' --out '$tmp/l.png' 2>'$tmp/err'; [ \$? -eq 2 ] && grep -q '3 names for 1 column' '$tmp/err'"
"$maglev" plot "$tmp/two.csv" --y gap_min,body_acc --labels "min gap;acc" --out "$tmp/tl.png" >"$tmp/tl.txt"
check "--labels on two keys: each column's name before each gap" \
	bash -c "grep -q 'panel 1: smallest gap \[mm\]: min gap, vehicle.gap = 10 mm; min gap, vehicle.gap = 12 mm' '$tmp/tl.txt' && grep -q 'panel 2: .*: acc, vehicle.gap = 10 mm' '$tmp/tl.txt'"
# --y: spaces around names, every missing column named, a hint
check "--y with spaces around the names: read" exit_code 0 \
	"$maglev" plot "$tmp/run.csv" --y "body_acc, gap_1" --out "$tmp/sp.png"
check "--y with two missing columns: both named, with a hint" bash -c \
	"! '$maglev' plot '$tmp/run.csv' --y gap_99,Body_Acc,gap1 --out '$tmp/m.png' 2>'$tmp/err' && grep -q \"no column 'gap_99'\" '$tmp/err' && grep -q \"no column 'Body_Acc' (did you mean body_acc\" '$tmp/err' && grep -q \"no column 'gap1'\" '$tmp/err'"
check "--y '?': the columns listed" bash -c "'$maglev' plot '$tmp/run.csv' --y '?' | grep -q '^  gap_1 \[m\]$'"
# a train's run: the default curves are the first car's
"$maglev" run scenes/default.scene --set train.cars=3 -q --csv "$tmp/train.csv"
check "a train's run plots by default (the first car's accelerations)" exit_code 0 \
	"$maglev" plot "$tmp/train.csv" --out "$tmp/train.png"
check "  named car 1" grep -q "car body acceleration, car 1; frame acceleration, car 1" "$tmp/out"
# a peak's companions: where and when, in m and s, never a gap in mm
"$maglev" plot "$tmp/sweep.csv" --y gap_min_x,body_acc_x --out "$tmp/cx.png" >"$tmp/cx.txt"
check "sweep: where the smallest gap was, in m with the other positions (one panel)" \
	grep -q "panel 1: length \[m\]: train front at the smallest gap; train front at the car body acceleration, peak" "$tmp/cx.txt"
# any CSV with a header: x is its first column unless told
printf 'speed [m/s],a [m/s^2],b [m/s^2]\n10,1,2\n20,2,3\n30,3,5\n' >"$tmp/any.csv"
check "a CSV of another kind: x its first column" bash -c \
	"'$maglev' plot '$tmp/any.csv' --out '$tmp/any.png' --y a,b | grep -q 'x: speed \[m/s\]'"
# the PNG says its resolution: --dpi 300 is 2400x1500 at 300 dpi (pHYs 11811 px/m)
"$maglev" plot "$tmp/run.csv" --dpi 300 --out "$tmp/d.png" >/dev/null
check "--dpi 300: the PNG records 300 dpi" "$py" -c "
import struct, sys
d = open('$tmp/d.png', 'rb').read()
i = d.find(b'pHYs')
x, y, u = struct.unpack('>IIB', d[i + 4:i + 13])
w, h = struct.unpack('>II', d[16:24])
sys.exit(0 if (w, h, x, y, u) == (2400, 1500, 11811, 11811, 1) else 1)"
# a run that ends in contact: the figure says how it ended and marks where
"$maglev" run scenes/yau2009-mg1.scene -q --csv "$tmp/mg1.csv" 2>/dev/null
"$maglev" plot "$tmp/mg1.csv" --out "$tmp/mg1.png" >"$tmp/mg1.txt"
check "a run that ended in contact: the figure's note says so, from the CSV's outcome line" \
	grep -q "note: the run ended early: CONTACT: magnet 1 touched the rail at t = 0.3854 s" "$tmp/mg1.txt"
check "  and a line marks the instant" grep -q "reference lines: 1 (1 labelled" "$tmp/mg1.txt"
check "a completed run: no note" bash -c "! grep -q 'note:' '$tmp/mixed.txt'"
# bode: gain over phase against f on a log axis
check "bode --out: one figure, frequency in Hz on decades" bash -c \
	"'$maglev' bode scenes/default.scene --out '$tmp/bode.png' | grep -q 'x: frequency \[Hz\]' && test -s '$tmp/bode.png'"
finish
