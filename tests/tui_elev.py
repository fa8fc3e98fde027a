"""Reads the elevation view from a dumped explorer screen (test_tui.sh): the
braille dots of its canvas (between the readout line, which starts with
't ', and the axis line, 'x along the route'), the x range of the axis and
the readout's numbers.  Prints what is asked:
  deck X        the topmost dot row at route position X (m), in dots
  car_front     x (m) of the front magnet's mark (the car's front end)
  dots X        how many dots the column at route position X (m) has
  readout KEY   the readout's t, x, settled (mm a dot of the settled line) or mm
                (mm a dot of the motion about it)"""
import re
import sys

lines = open(sys.argv[1], encoding="utf-8").read().split("\n")
top = next(i for i, l in enumerate(lines) if re.match(r"t [0-9.]+ s +x ", l))
axis = next(i for i, l in enumerate(lines) if "x along the route" in l)
readout = lines[top]
m = re.match(r"t ([0-9.]+) s +x ([-0-9.]+) m ", readout)
s = re.match(r"1 dot: .*settled line[^0-9]* ([0-9.e+-]+) mm.* motion about it[^0-9]* ([0-9.e+-]+) mm",
             lines[top + 1])
values = {"t": float(m.group(1)), "x": float(m.group(2)), "settled": float(s.group(1)),
          "mm": float(s.group(2))}
top += 1  # the scales' line: the canvas starts under it
if lines[top + 1].startswith("car: "):  # and the line naming the parts
    top += 1
ax = re.findall(r"(-?[0-9.]+) m", lines[axis])
x0, x1 = float(ax[0]), float(ax[-1])
px = 2 * 80
dots = set()
for row, l in enumerate(lines[top + 1:axis]):
    for col, ch in enumerate(l):
        cp = ord(ch)
        if 0x2800 <= cp < 0x2900:
            b = cp - 0x2800
            for bit, (dx, dy) in enumerate([(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (1, 2), (0, 3), (1, 3)]):
                if b & (1 << bit):
                    dots.add((2 * col + dx, 4 * row + dy))


def column(x):
    return round((x - x0) / (x1 - x0) * (px - 1))


what = sys.argv[2]
if what == "deck":
    c = column(float(sys.argv[3]))
    print(min(y for (x, y) in dots if x == c))
elif what == "dots":
    c = column(float(sys.argv[3]))
    print(sum(1 for (x, y) in dots if x == c))
elif what == "car_front":
    # the magnets are marked by a glyph under the frame (view_elev.c), the front
    # one (magnet 1) at the car's front end: the rightmost mark's cell, in x
    cols = [col for l in lines[top + 1:axis] for col, ch in enumerate(l) if ch == "\u2502"]
    print(x0 + (x1 - x0) * (2 * max(cols) + 0.5) / (px - 1))
elif what == "readout":
    print(values[sys.argv[3]])
