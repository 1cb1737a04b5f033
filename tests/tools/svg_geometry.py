#!/usr/bin/python3
"""Reads what a cairo SVG draws, with Python's own XML parser, and prints it as one JSON document.

The tests of the pictures (tests/gripper_picture_test.cpp, tests/plot_test.cpp) check the geometry
of the drawings on this reading rather than on the drawing code's own numbers.

cairo's SVG surface writes text as glyph outlines: each glyph is a <symbol id="glyphF-N"> in <defs>
holding one <path>, placed by <use xlink:href="#glyphF-N" x=".." y=".."/>; text drawn with
cairo_text_path (the labels with a white halo) is a plain <path>, written twice with the same path
data, first stroked white (the halo) and then filled. Every other stroke or fill is one <path>
with a style attribute and absolute M, L, C and Z commands (px). Groups (<g>) may carry a transform.

Output:
  width, height     the canvas, px (the root's width and height, "px" stripped)
  glyphs            [x0, y0, x1, y1] per placed glyph: the box of its outline's points (curve
                    control points included, so never smaller than the glyph) in canvas px
  halo_labels       [x0, y0, x1, y1] per haloed text path (the filled one), same rule
  paths             per <path> outside <defs>: style items, "subpaths" (points, px: the end points
                    of the segments) and "closed" (per subpath, ended by Z)

Usage: svg_geometry.py FILE.svg
"""

import json
import math
import re
import sys
import xml.etree.ElementTree as ET

SVG = "{http://www.w3.org/2000/svg}"
XLINK = "{http://www.w3.org/1999/xlink}"


def mul(m, n):
    """The affine map m after n, as SVG matrices (a, b, c, d, e, f)."""
    a, b, c, d, e, f = m
    a2, b2, c2, d2, e2, f2 = n
    return (a * a2 + c * b2, b * a2 + d * b2, a * c2 + c * d2, b * c2 + d * d2,
            a * e2 + c * f2 + e, b * e2 + d * f2 + f)


def apply(m, p):
    a, b, c, d, e, f = m
    return (a * p[0] + c * p[1] + e, b * p[0] + d * p[1] + f)


IDENTITY = (1.0, 0.0, 0.0, 1.0, 0.0, 0.0)


def parse_transform(text):
    """SVG 1.1 section 7.6: a list of matrix(), translate(), scale(), rotate(); left to right."""
    m = IDENTITY
    if not text:
        return m
    for kind, args in re.findall(r"(\w+)\s*\(([^)]*)\)", text):
        v = [float(x) for x in re.split(r"[\s,]+", args.strip()) if x]
        if kind == "matrix" and len(v) == 6:
            t = tuple(v)
        elif kind == "translate" and len(v) in (1, 2):
            t = (1.0, 0.0, 0.0, 1.0, v[0], v[1] if len(v) == 2 else 0.0)
        elif kind == "scale" and len(v) in (1, 2):
            t = (v[0], 0.0, 0.0, v[1] if len(v) == 2 else v[0], 0.0, 0.0)
        elif kind == "rotate" and len(v) == 1:
            r = math.radians(v[0])
            t = (math.cos(r), math.sin(r), -math.sin(r), math.cos(r), 0.0, 0.0)
        else:
            raise ValueError("transform not understood: " + text)
        m = mul(m, t)
    return m


TOKEN = re.compile(r"[MLCZmlcz]|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def parse_path(d, m):
    """Absolute M, L, C, Z (all cairo writes). Returns (subpaths, closed); each point is mapped by m;
    every point of a C (control points too) is kept in `all_points`."""
    subpaths, closed, all_points = [], [], []
    command, args = None, []
    need = {"M": 2, "L": 2, "C": 6, "Z": 0}
    for tok in TOKEN.findall(d or ""):
        if tok.isalpha():
            if tok not in need:
                raise ValueError("path command not understood: " + tok)
            if args:
                raise ValueError("path command cut short in: " + d[:80])
            command = tok
            if tok == "Z":
                if not subpaths:
                    raise ValueError("Z before M")
                closed[-1] = True
            continue
        if command is None or need[command] == 0:
            raise ValueError("number without a command in: " + d[:80])
        args.append(float(tok))
        if len(args) < need[command]:
            continue
        pts = [apply(m, (args[i], args[i + 1])) for i in range(0, len(args), 2)]
        all_points.extend(pts)
        if command == "M":
            subpaths.append([pts[-1]])
            closed.append(False)
            command = "L"
        else:
            if not subpaths:
                raise ValueError("segment before M")
            subpaths[-1].append(pts[-1])
        args = []
    if args:
        raise ValueError("path data ends mid-command: " + d[:80])
    return subpaths, closed, all_points


def box(points):
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    return [min(xs), min(ys), max(xs), max(ys)]


def style_items(text):
    out = {}
    for item in (text or "").split(";"):
        if ":" in item:
            k, v = item.split(":", 1)
            out[k.strip()] = v.strip()
    return out


def px(text):
    return float(re.sub(r"(px|pt)$", "", text.strip()))


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    root = ET.parse(argv[1]).getroot()
    if root.tag != SVG + "svg":
        raise ValueError("the root is not <svg>: " + root.tag)
    # Glyph outlines by id, in the glyph's own units (the <use> places its origin).
    symbols = {}
    for sym in root.iter(SVG + "symbol"):
        pts = []
        for p in sym.iter(SVG + "path"):
            pts.extend(parse_path(p.get("d"), IDENTITY)[2])
        symbols[sym.get("id")] = pts
    glyphs, paths = [], []

    def walk(el, m, in_defs):
        tag = el.tag
        if tag in (SVG + "defs", SVG + "symbol", SVG + "clipPath", SVG + "mask"):
            in_defs = True
        m = mul(m, parse_transform(el.get("transform")))
        if tag == SVG + "use" and not in_defs:
            ref = (el.get(XLINK + "href") or el.get("href") or "").lstrip("#")
            pts = symbols.get(ref)
            if pts is None:
                raise ValueError("<use> of an unknown symbol: " + ref)
            if pts:  # a space is an empty symbol: nothing drawn
                at = mul(m, (1.0, 0.0, 0.0, 1.0, float(el.get("x", 0)), float(el.get("y", 0))))
                glyphs.append(box([apply(at, p) for p in pts]))
        if tag == SVG + "path" and not in_defs:
            subpaths, closed, all_points = parse_path(el.get("d"), m)
            # The lone point cairo writes after each Z (the pen's place) draws nothing.
            keep = [i for i, s in enumerate(subpaths) if len(s) >= 2]
            paths.append({"style": style_items(el.get("style")), "d": el.get("d"),
                          "subpaths": [subpaths[i] for i in keep],
                          "closed": [closed[i] for i in keep],
                          "box": box(all_points) if all_points else None})
        for child in el:
            walk(child, m, in_defs)

    walk(root, IDENTITY, False)
    # Haloed text: a white stroke followed by a fill of the same path data.
    halo_labels = []
    for prev, cur in zip(paths, paths[1:]):
        white = prev["style"].get("stroke") == "rgb(100%,100%,100%)"
        if white and prev["style"].get("fill") == "none" and cur["d"] == prev["d"] and \
                cur["style"].get("fill", "none") != "none" and cur["box"]:
            halo_labels.append(cur["box"])
    for p in paths:
        del p["d"]
    out = {"width": px(root.get("width")), "height": px(root.get("height")), "glyphs": glyphs,
           "halo_labels": halo_labels, "paths": paths}
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
