#!/usr/bin/env python3
"""Writes holdfast's own part library (run from this folder; the output is committed).

Parts of the kinds vacuum grippers handle: laser-cut sheet-metal blanks with holes and slots,
brackets, a car-door inner panel outline (DXF faces in mm, $INSUNITS = 4: their material, loads
and cup come from a batch defaults file, e.g. instances/defaults/sheet_steel_2mm.json), and glass
panes, wooden boards, PCB panels, tiles and carton lids (JSON instances with their own material
and friction, merged over the defaults: `holdfast batch instances/library --defaults ...`).

Materials of the JSON parts, with their sources:
- float glass 2500 kg/m^3 (EN 572-1); birch plywood 680 kg/m^3 (EN 636, makers' data);
  MDF 750 kg/m^3 (EN 622-5, makers' data 700-800); FR-4 1850 kg/m^3 (IPC-4101, laminate
  makers' data 1.80-1.90 g/cm^3); porcelain stoneware tile 2300 kg/m^3 at 8-10 mm (ISO 13006
  group BIa, makers' data: about 20-23 kg/m^2 at 10 mm); corrugated board 0.5 kg/m^2
  (single-wall B flute, about 450-600 g/m^2 in FEFCO data).
- friction 0.5 for glass, wood, metal and stone and 0.6 for rough surfaces (Schmalz reference
  values; the same source as instances/defaults/); safety 2.0 on porous boards and cartons.
"""
import json
import math

# ---- DXF ------------------------------------------------------------------------------------


def dxf(loops, circles=()):
    """DXF R2000 (AC1015) in mm, $INSUNITS = 4, written by ezdxf (Debian python3-ezdxf) so that
    CAD programs and ezdxf's audit take it as it is: closed LWPOLYLINEs [(points, bulges)] and
    CIRCLEs [(c, r)] on layer 0. ezdxf's fixed metadata makes the output the same on every run."""
    import io

    import ezdxf

    ezdxf.options.write_fixed_meta_data_for_testing = True
    doc = ezdxf.new("R2000", setup=False)
    doc.units = 4  # mm
    doc.header["$MEASUREMENT"] = 1  # metric
    msp = doc.modelspace()
    for points, bulges in loops:
        vertices = [(round(x, 4), round(y, 4), round(bulges[i], 6) if bulges else 0.0)
                    for i, (x, y) in enumerate(points)]
        msp.add_lwpolyline(vertices, format="xyb", close=True)
    for (cx, cy), r in circles:
        msp.add_circle((round(cx, 4), round(cy, 4)), round(r, 4))
    doc.header["$EXTMIN"], doc.header["$EXTMAX"] = _extents(msp)
    stream = io.StringIO()
    doc.write(stream)
    return stream.getvalue()


def _extents(msp):
    from ezdxf import bbox

    box = bbox.extents(msp)
    return (box.extmin.x, box.extmin.y, 0.0), (box.extmax.x, box.extmax.y, 0.0)


def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)], None


def slot(cx, cy, length, width, angle_deg=0.0):
    """A stadium (two straight sides, two half circles as bulge 1 arcs), counter-clockwise."""
    a = math.radians(angle_deg)
    ux, uy = math.cos(a), math.sin(a)
    vx, vy = -uy, ux
    h, r = 0.5 * (length - width), 0.5 * width
    pts = [(cx - h * ux - r * vx, cy - h * uy - r * vy), (cx + h * ux - r * vx, cy + h * uy - r * vy),
           (cx + h * ux + r * vx, cy + h * uy + r * vy), (cx - h * ux + r * vx, cy - h * uy + r * vy)]
    return pts, [0.0, 1.0, 0.0, 1.0]


def rounded_rect(x0, y0, x1, y1, r):
    """Corners of radius r as quarter arcs (bulge tan(90/4) deg)."""
    b = math.tan(math.radians(22.5))
    pts = [(x0 + r, y0), (x1 - r, y0), (x1, y0 + r), (x1, y1 - r), (x1 - r, y1), (x0 + r, y1),
           (x0, y1 - r), (x0, y0 + r)]
    return pts, [0.0, b, 0.0, b, 0.0, b, 0.0, b]


def polygon(points):
    return list(points), None


def bolt_circle(cx, cy, radius, n, hole_r, phase=0.0):
    return [((cx + radius * math.cos(phase + 2 * math.pi * k / n),
              cy + radius * math.sin(phase + 2 * math.pi * k / n)), hole_r) for k in range(n)]


def grid(x0, y0, nx, ny, pitch_x, pitch_y, r):
    return [((x0 + i * pitch_x, y0 + j * pitch_y), r) for i in range(nx) for j in range(ny)]


DXF_PARTS = {
    "sheet_metal/blank_400x300_corner_holes": ([rect(0, 0, 400, 300)],
                                               grid(20, 20, 2, 2, 360, 260, 6)),
    "sheet_metal/blank_600x250_two_slots": ([rect(0, 0, 600, 250), slot(150, 125, 80, 16),
                                             slot(450, 125, 80, 16)], ()),
    "sheet_metal/disc_300_centre_hole": ([], [((0, 0), 150), ((0, 0), 30)]),
    "sheet_metal/flange_250_bolt_circle": ([rounded_rect(-125, -125, 125, 125, 20)],
                                           [((0, 0), 50)] + bolt_circle(0, 0, 90, 8, 7)),
    "sheet_metal/perforated_panel_500x400": ([rect(0, 0, 500, 400)],
                                             grid(70, 80, 4, 3, 120, 120, 15)),
    "sheet_metal/frame_600x400_window": ([rect(0, 0, 600, 400), rect(150, 125, 450, 275)],
                                         grid(25, 25, 2, 2, 550, 350, 5)),
    "sheet_metal/hexagon_blank_350": ([polygon([(175 * math.cos(math.pi * k / 3),
                                                 175 * math.sin(math.pi * k / 3)) for k in range(6)])],
                                      [((0, 0), 25)]),
    "sheet_metal/slotted_strip_1200x150": ([rect(0, 0, 1200, 150)] +
                                           [slot(150 + 300 * k, 75, 60, 12, 90) for k in range(4)], ()),
    "sheet_metal/tab_60x40_too_small": ([rect(0, 0, 60, 40)], [((30, 20), 5)]),
    "brackets/l_bracket_300x200": ([polygon([(0, 0), (300, 0), (300, 60), (60, 60), (60, 200), (0, 200)])],
                                   [((30, 30), 6), ((270, 30), 6), ((30, 170), 6)]),
    "brackets/u_bracket_blank_400x250": ([polygon([(0, 0), (400, 0), (400, 250), (320, 250), (320, 80),
                                                   (80, 80), (80, 250), (0, 250)])],
                                         [((40, 40), 8), ((360, 40), 8), ((200, 40), 8)]),
    "brackets/gusset_250": ([polygon([(0, 0), (250, 0), (0, 250)])], [((60, 60), 10)]),
    "brackets/mounting_plate_slots_450x300": ([rounded_rect(0, 0, 450, 300, 15), slot(80, 150, 120, 14, 90),
                                               slot(370, 150, 120, 14, 90)], [((225, 150), 40)]),
}


def car_door_inner():
    """A car front-door inner panel outline (mm): a hinge-side edge, a sill, the lock side and the
    belt line, with the window opening above the belt, the speaker hole, access holes and slots."""
    outer = [(0, 0), (1050, 0), (1120, 60), (1150, 250), (1150, 520), (1100, 560), (1000, 600),
             (900, 1000), (820, 1080), (150, 1080), (60, 1000), (0, 600)]
    window = [(140, 640), (960, 640), (880, 980), (200, 980)]
    loops = [polygon(outer), polygon(window), rect(700, 250, 900, 420), slot(400, 120, 160, 40),
             slot(1060, 330, 120, 30, 90)]
    circles = [((250, 320), 85), ((560, 460), 25), ((150, 520), 18), ((950, 120), 18)]
    return loops, circles


DXF_PARTS["sheet_metal/car_door_inner_panel"] = car_door_inner()

# ---- JSON instances -------------------------------------------------------------------------


def circle_pts(cx, cy, r, n=24, hole=False):
    pts = [(cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n)) for k in range(n)]
    return [[round(x, 3), round(y, 3)] for x, y in pts]


def rect_pts(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def instance(name, description, outer, holes, thickness_mm, friction, cup, safety=1.5, density=None,
             areal=None):
    part = {"face": {"outer": outer}}
    if holes:
        part["face"]["holes"] = holes
    if areal is not None:
        part["areal_density"] = areal
    if density is not None:
        part["density"] = density
    part["thickness"] = thickness_mm
    part["friction"] = friction
    return {
        "name": name,
        "description": description,
        "units": {"length": "mm"},
        "part": part,
        "safety": {"detach": safety, "slip": max(safety, 2.0)},
        "optimize": {"cup": {"catalog": cup}, "count": 4, "objective": "hold", "margin": 5, "gap": 5},
    }


GLASS = dict(density=2500, friction=0.5)
PLY = dict(density=680, friction=0.5, safety=2.0)
JSON_PARTS = {
    "glass/pane_1200x800_6mm": instance("pane-1200x800", "Float glass pane 1200 x 800 x 6 mm.",
                                        rect_pts(0, 0, 1200, 800), [], thickness_mm=6, cup="flat-80", **GLASS),
    "glass/pane_2000x1000_8mm": instance("pane-2000x1000", "Float glass pane 2000 x 1000 x 8 mm (40 kg).",
                                         rect_pts(0, 0, 2000, 1000), [], thickness_mm=8, cup="flat-100", **GLASS),
    "glass/shower_screen_900x2000_8mm": instance(
        "shower-screen", "Toughened shower screen 900 x 2000 x 8 mm, two hinge holes and a handle hole.",
        rect_pts(0, 0, 900, 2000), [circle_pts(60, 300, 12), circle_pts(60, 1700, 12), circle_pts(820, 1000, 10)],
        thickness_mm=8, cup="flat-100", **GLASS),
    "glass/cabinet_door_400x600_4mm": instance("cabinet-door", "Glass cabinet door 400 x 600 x 4 mm.",
                                               rect_pts(0, 0, 400, 600), [], thickness_mm=4, cup="flat-50", **GLASS),
    "wood/plywood_2500x1250_18mm": instance("plywood-sheet", "Full birch plywood sheet 2500 x 1250 x 18 mm (38 kg).",
                                            rect_pts(0, 0, 2500, 1250), [], thickness_mm=18, cup="flat-100", **PLY),
    "wood/shelf_800x300_18mm": instance("shelf", "Plywood shelf 800 x 300 x 18 mm.", rect_pts(0, 0, 800, 300), [],
                                        thickness_mm=18, cup="flat-60", **PLY),
    "wood/worktop_1800x600_sink_cutout": instance(
        "worktop", "Plywood worktop 1800 x 600 x 18 mm with an 800 x 450 sink cut-out.",
        rect_pts(0, 0, 1800, 600), [[[500, 75], [500, 525], [1300, 525], [1300, 75]]], thickness_mm=18,
        cup="flat-80", **PLY),
    "wood/mdf_panel_600x400_hand_hole": instance(
        "mdf-panel", "MDF panel 600 x 400 x 12 mm (750 kg/m^3) with a hand hole.", rect_pts(0, 0, 600, 400),
        [[[250, 320], [350, 320], [350, 350], [250, 350]][::-1]], density=750, thickness_mm=12, friction=0.5,
        cup="flat-50", safety=2.0),
    "pcb/panel_250x200_fr4": instance(
        "pcb-panel-250x200", "FR-4 PCB panel 250 x 200 x 1.6 mm with four tooling holes and two routed slots.",
        rect_pts(0, 0, 250, 200),
        [circle_pts(8, 8, 1.6, 12), circle_pts(242, 8, 1.6, 12), circle_pts(8, 192, 1.6, 12), circle_pts(242, 192, 1.6, 12),
         rect_pts(20, 98, 230, 102)[::-1]],
        density=1850, thickness_mm=1.6, friction=0.5, cup="flat-20"),
    "pcb/panel_160x100_fr4": instance("pcb-panel-160x100", "Euro-card FR-4 board 160 x 100 x 1.6 mm.",
                                      rect_pts(0, 0, 160, 100), [], density=1850, thickness_mm=1.6, friction=0.5,
                                      cup="flat-15"),
    "tiles/tile_300x300_8mm": instance("tile-300", "Porcelain stoneware tile 300 x 300 x 8 mm.", rect_pts(0, 0, 300, 300),
                                       [], density=2300, thickness_mm=8, friction=0.5, cup="flat-40"),
    "tiles/tile_600x600_10mm": instance("tile-600", "Porcelain stoneware tile 600 x 600 x 10 mm.",
                                        rect_pts(0, 0, 600, 600), [], density=2300, thickness_mm=10, friction=0.5,
                                        cup="flat-60"),
    "tiles/tile_1200x600_rough": instance("tile-1200x600", "Porcelain tile 1200 x 600 x 10 mm, structured (rough) face.",
                                          rect_pts(0, 0, 1200, 600), [], density=2300, thickness_mm=10, friction=0.6,
                                          cup="bellows-80", safety=2.0),
    "cartons/lid_400x300": instance("carton-lid-400x300", "Corrugated carton lid 400 x 300 mm (0.5 kg/m^2, 3 mm).",
                                    rect_pts(0, 0, 400, 300), [], density=None, areal=0.5, thickness_mm=3, friction=0.5,
                                    cup="bellows-40", safety=2.0),
    "cartons/lid_600x400_hand_holes": instance(
        "carton-lid-600x400", "Corrugated carton lid 600 x 400 mm with two hand holes (0.5 kg/m^2, 3 mm).",
        rect_pts(0, 0, 600, 400), [rect_pts(40, 170, 70, 230)[::-1], rect_pts(530, 170, 560, 230)[::-1]],
        density=None, areal=0.5, thickness_mm=3, friction=0.5, cup="bellows-40", safety=2.0),
}

if __name__ == "__main__":
    import os
    for name, (loops, circles) in DXF_PARTS.items():
        os.makedirs(os.path.dirname(name), exist_ok=True)
        with open(name + ".dxf", "w") as f:
            f.write(dxf(loops, circles))
    for name, doc in JSON_PARTS.items():
        os.makedirs(os.path.dirname(name), exist_ok=True)
        with open(name + ".json", "w") as f:
            f.write(json.dumps(doc, indent=1) + "\n")
    print(len(DXF_PARTS), "DXF faces,", len(JSON_PARTS), "JSON instances")
