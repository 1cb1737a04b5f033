#!/usr/bin/env python3
"""Writes the small DXF files of tests/dxf (run from this folder; the files are committed).

Each file is a minimal ASCII DXF: a HEADER with $INSUNITS where units matter, one ENTITIES
section. The expected numbers are in tests/dxf_face_test.cpp next to each test.

Not made here: huge_vertex_count.dxf, fuzz_dxf's finding of 2026-12-15 (an LWPOLYLINE whose
vertex count overflows, on which dxflib asked for a 16 EiB allocation), kept byte for byte."""
import math
import random


def header(insunits=None):
    out = ["0", "SECTION", "2", "HEADER", "9", "$ACADVER", "1", "AC1015"]
    if insunits is not None:
        out += ["9", "$INSUNITS", "70", str(insunits)]
    return out + ["0", "ENDSEC"]


def entities(*items):
    out = ["0", "SECTION", "2", "ENTITIES"]
    for it in items:
        out += it
    return out + ["0", "ENDSEC"]


def lwpolyline(points, closed=True, bulges=None, extra=()):
    out = ["0", "LWPOLYLINE", "8", "0", "90", str(len(points)), "70", "1" if closed else "0"]
    out += list(extra)
    for i, (x, y) in enumerate(points):
        out += ["10", repr(float(x)), "20", repr(float(y))]
        if bulges and bulges[i]:
            out += ["42", repr(float(bulges[i]))]
    return out


def polyline(points, bulges, closed=True):
    out = ["0", "POLYLINE", "8", "0", "66", "1", "10", "0.0", "20", "0.0", "30", "0.0",
           "70", "1" if closed else "0"]
    for (x, y), b in zip(points, bulges):
        out += ["0", "VERTEX", "8", "0", "10", repr(float(x)), "20", repr(float(y)), "30", "0.0"]
        if b:
            out += ["42", repr(float(b))]
    return out + ["0", "SEQEND", "8", "0"]


def line(a, b):
    return ["0", "LINE", "8", "0", "10", repr(float(a[0])), "20", repr(float(a[1])), "30", "0.0",
            "11", repr(float(b[0])), "21", repr(float(b[1])), "31", "0.0"]


def arc(c, r, a1, a2):
    return ["0", "ARC", "8", "0", "10", repr(float(c[0])), "20", repr(float(c[1])), "30", "0.0",
            "40", repr(float(r)), "50", repr(float(a1)), "51", repr(float(a2))]


def circle(c, r, extrusion=None):
    out = ["0", "CIRCLE", "8", "0", "10", repr(float(c[0])), "20", repr(float(c[1])), "30", "0.0",
           "40", repr(float(r))]
    if extrusion:
        out += ["210", repr(float(extrusion[0])), "220", repr(float(extrusion[1])), "230",
                repr(float(extrusion[2]))]
    return out


def text(p, s):
    return ["0", "TEXT", "8", "0", "10", repr(float(p[0])), "20", repr(float(p[1])), "30", "0.0",
            "40", "2.5", "1", s]


def point(p):
    return ["0", "POINT", "8", "0", "10", repr(float(p[0])), "20", repr(float(p[1])), "30", "0.0"]


def spline():
    out = ["0", "SPLINE", "8", "0", "70", "8", "71", "3", "72", "8", "73", "4"]
    for k in [0, 0, 0, 0, 1, 1, 1, 1]:
        out += ["40", str(float(k))]
    for x, y in [(0, 0), (10, 20), (20, -20), (30, 0)]:
        out += ["10", str(float(x)), "20", str(float(y)), "30", "0.0"]
    return out


def ellipse(c, major, ratio, t0=0.0, t1=2 * math.pi):
    return ["0", "ELLIPSE", "8", "0", "10", repr(float(c[0])), "20", repr(float(c[1])), "30", "0.0",
            "11", repr(float(major[0])), "21", repr(float(major[1])), "31", "0.0",
            "40", repr(float(ratio)), "41", repr(float(t0)), "42", repr(float(t1))]


def nurbs(degree, knots, points, weights, flags=8):
    out = ["0", "SPLINE", "8", "0", "70", str(flags), "71", str(degree), "72", str(len(knots)),
           "73", str(len(points)), "74", "0"]
    for k in knots:
        out += ["40", repr(float(k))]
    for w in weights:
        out += ["41", repr(float(w))]
    for x, y in points:
        out += ["10", repr(float(x)), "20", repr(float(y)), "30", "0.0"]
    return out


def insert(name, p, sx=1.0, sy=1.0, angle=0.0, array=None):
    out = ["0", "INSERT", "8", "0", "2", name, "10", repr(float(p[0])), "20", repr(float(p[1])),
           "30", "0.0", "41", repr(float(sx)), "42", repr(float(sy)), "43", "1.0",
           "50", repr(float(angle))]
    if array:  # (columns, rows, column spacing, row spacing)
        out += ["70", str(array[0]), "71", str(array[1]), "44", repr(float(array[2])),
                "45", repr(float(array[3]))]
    return out


def blocks(*defs):
    out = ["0", "SECTION", "2", "BLOCKS"]
    for name, base, items in defs:
        out += ["0", "BLOCK", "8", "0", "2", name, "70", "0", "10", repr(float(base[0])),
                "20", repr(float(base[1])), "30", "0.0", "3", name]
        for it in items:
            out += it
        out += ["0", "ENDBLK", "8", "0"]
    return out + ["0", "ENDSEC"]


def write(name, groups):
    with open(name, "w", newline="\n") as f:
        f.write("\n".join(groups + ["0", "EOF"]) + "\n")


# A slot (stadium) 100 x 40 mm: two straight sides and two half-circle ends as bulges of 1.
write("bulge_slot.dxf", header(4) + entities(
    lwpolyline([(0, 0), (100, 0), (100, 40), (0, 40)], bulges=[0, 1, 0, 1])))

# A plate 80 x 50 mm with the corner (80, 50) rounded (R10) made of LINE and ARC entities in
# mixed order and direction, and a CIRCLE hole R10 at (30, 25).
write("line_arc_chain.dxf", header(4) + entities(
    line((0, 50), (70, 50)), line((80, 0), (0, 0)), arc((70, 40), 10, 0, 90),
    circle((30, 25), 10), line((80, 0), (80, 40)), line((0, 0), (0, 50))))

# A plate 200 x 100 mm with a slot hole (100 x 40 between the arc centres' ends, R20) made of
# two LINEs and two ARCs (ARCs always run counter-clockwise in the file).
write("slot_hole_chain.dxf", header(4) + entities(
    lwpolyline([(0, 0), (200, 0), (200, 100), (0, 100)]),
    line((50, 30), (150, 30)), arc((150, 50), 20, 270, 90), line((150, 70), (50, 70)),
    arc((50, 50), 20, 90, 270)))

# A square 100 x 100 mm with a CIRCLE hole R20 at its centre.
write("circle_hole.dxf", header(4) + entities(
    lwpolyline([(0, 0), (100, 0), (100, 100), (0, 100)]), circle((50, 50), 20)))

# An old-style POLYLINE (VERTEX ... SEQEND) in inches: a 4 x 2 in rectangle whose right side
# bulges out as a half circle (bulge -1 traversed clockwise).
write("polyline_inch.dxf", header(1) + entities(
    polyline([(0, 0), (0, 2), (4, 2), (4, 0)], [0, 0, -1, 0])))

# A plate -40..0 x 0..20 mm with a CIRCLE hole whose centre is given in its object coordinate
# system with extrusion (0, 0, -1): OCS (20, 10) is WCS (-20, 10).
write("mirrored_circle.dxf", header(4) + entities(
    lwpolyline([(-40, 0), (0, 0), (0, 20), (-40, 20)]), circle((20, 10), 5, (0, 0, -1))))

# Three LINEs of a triangle; the last stops 0.4 mm short of the first's start.
write("open_loop.dxf", header(4) + entities(
    line((0, 0), (50, 0)), line((50, 0), (25, 40)), line((25, 40), (0.4, 0))))

# Nothing drawn but annotation.
write("unsupported_only.dxf", header(4) + entities(text((0, 0), "PART 12"), point((5, 5))))

# A 200 x 100 mm plate with corners rounded to 10 mm (bulge tan(22.5 deg) on each quarter arc)
# and a round hole of radius 15 mm at (60, 50).
q = math.tan(math.pi / 8)
write("rounded_plate_round_hole.dxf", header(4) + entities(
    lwpolyline([(10, 0), (190, 0), (200, 10), (200, 90), (190, 100), (10, 100), (0, 90), (0, 10)],
               bulges=[0, q, 0, q, 0, q, 0, q]),
    circle((60, 50), 15)))

# An ELLIPSE outline (semi-axes 100 and 50 mm, the major axis towards (60, 80)) with a hole
# made of two elliptical arcs (semi-axes 20 and 10 mm about (-30, 0), the major axis along x,
# one half each).
write("ellipse_plate.dxf", header(4) + entities(
    ellipse((0, 0), (60, 80), 0.5),
    ellipse((-30, 0), (20, 0), 0.5, 0.0, math.pi),
    ellipse((-30, 0), (20, 0), 0.5, math.pi, 2 * math.pi)))

# A rational quadratic SPLINE that is exactly a circle of radius 50 mm about (100, 100): nine
# control points on the square around it, weights 1 and sqrt(2)/2, knots doubled at quarters.
r, cx, cy, w = 50.0, 100.0, 100.0, math.sqrt(0.5)
write("nurbs_circle.dxf", header(4) + entities(nurbs(
    2, [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1],
    [(cx + r, cy), (cx + r, cy + r), (cx, cy + r), (cx - r, cy + r), (cx - r, cy),
     (cx - r, cy - r), (cx, cy - r), (cx + r, cy - r), (cx + r, cy)],
    [1, w, 1, w, 1, w, 1, w, 1])))

# Blocks: PLATE (base point (5, 5)) is a 40 x 20 rectangle from the origin with block HOLE (a
# circle of radius 4 about its origin) inserted at (10, 10); the model inserts PLATE at
# (100, 50), scaled 2, turned 30 degrees. The part: an 80 x 40 mm plate with a hole of radius
# 8 mm at (100, 50) + R(30 deg) (10, 10).
write("inserted_plate.dxf", header(4) + blocks(
    ("HOLE", (0, 0), [circle((0, 0), 4)]),
    ("PLATE", (5, 5), [lwpolyline([(0, 0), (40, 0), (40, 20), (0, 20)]), insert("HOLE", (10, 10))]),
) + entities(insert("PLATE", (100, 50), 2.0, 2.0, 30.0)))

# The same, mirrored: x scale -2. The hole at (100, 50) + R(30 deg) (-10, 10).
write("inserted_plate_mirrored.dxf", header(4) + blocks(
    ("HOLE", (0, 0), [circle((0, 0), 4)]),
    ("PLATE", (5, 5), [lwpolyline([(0, 0), (40, 0), (40, 20), (0, 20)]), insert("HOLE", (10, 10))]),
) + entities(insert("PLATE", (100, 50), -2.0, 2.0, 30.0)))

# Arrays of arrays: 100 x 100 copies of a block of 100 x 100 copies of a small circle, 1e8
# blocks placed, beyond the reader's budget of 1e5.
write("insert_bomb.dxf", header(4) + blocks(
    ("DOT", (0, 0), [circle((0, 0), 0.1)]),
    ("ROW", (0, 0), [insert("DOT", (0, 0), array=(100, 100, 1, 1))]),
) + entities(lwpolyline([(-1, -1), (20000, -1), (20000, 20000), (-1, 20000)]),
             insert("ROW", (0, 0), array=(100, 100, 150, 150))))

# A block that inserts itself, and an INSERT of a block that is not defined.
write("insert_self.dxf", header(4) + blocks(
    ("LOOP", (0, 0), [circle((0, 0), 1), insert("LOOP", (1, 1))]),
) + entities(lwpolyline([(-10, -10), (10, -10), (10, 10), (-10, 10)]), insert("LOOP", (0, 0))))
write("insert_undefined.dxf", header(4) + entities(
    lwpolyline([(-10, -10), (10, -10), (10, 10), (-10, 10)]), insert("NOWHERE", (0, 0))))

# An outline plus an open SPLINE inside it: a loop that does not close.
write("spline.dxf", header(4) + entities(
    lwpolyline([(0, 0), (100, 0), (100, 100), (0, 100)]), spline()))

# An empty ENTITIES section.
write("no_entities.dxf", header(4) + entities())

# Two squares side by side: the second lies outside the first.
write("two_parts.dxf", header(4) + entities(
    lwpolyline([(0, 0), (10, 0), (10, 10), (0, 10)]),
    lwpolyline([(20, 0), (29, 0), (29, 9), (20, 9)])))

# Binary garbage under a .dxf name (fixed seed: the file is reproducible).
rng = random.Random(4)
with open("garbage.dxf", "wb") as f:
    f.write(bytes(rng.randrange(256) for _ in range(512)))
