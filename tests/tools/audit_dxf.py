#!/usr/bin/python3
"""Reads a DXF with ezdxf (an independent reader) and prints what a CAD program would see, as
JSON: the audit's errors and fixes, the header's units and extents, the layers and their
colours, and every model space entity with blocks expanded (INSERTs as their virtual entities in
world coordinates, with the INSERT's attributes).

usage: audit_dxf.py FILE.dxf
"""
import json
import sys

import ezdxf
from ezdxf import bbox


def entity_json(e):
    t = e.dxftype()
    d = {"type": t, "layer": e.dxf.layer}
    if t == "CIRCLE":
        d.update(center=list(e.dxf.center)[:2], radius=e.dxf.radius)
    elif t == "ARC":
        d.update(center=list(e.dxf.center)[:2], radius=e.dxf.radius,
                 start=e.dxf.start_angle, end=e.dxf.end_angle)
    elif t == "LINE":
        d.update(start=list(e.dxf.start)[:2], end=list(e.dxf.end)[:2])
    elif t == "LWPOLYLINE":
        d.update(closed=bool(e.closed), points=[[p[0], p[1], p[4]] for p in e.get_points("xyseb")])
    elif t in ("TEXT", "ATTRIB"):
        d.update(text=e.dxf.text, height=e.dxf.height, insert=list(e.dxf.insert)[:2])
        if t == "ATTRIB":
            d.update(tag=e.dxf.tag, invisible=bool(e.dxf.flags & 1))
    return d


def main():
    doc = ezdxf.readfile(sys.argv[1])  # strict: a structural error raises
    auditor = doc.audit()
    out = {
        "version": doc.dxfversion,
        "errors": [str(x.message) for x in auditor.errors],
        "fixes": [str(x.message) for x in auditor.fixes],
        "insunits": doc.header.get("$INSUNITS"),
        "extmin": list(doc.header.get("$EXTMIN", (0, 0, 0)))[:2] if "$EXTMIN" in doc.header else None,
        "extmax": list(doc.header.get("$EXTMAX", (0, 0, 0)))[:2] if "$EXTMAX" in doc.header else None,
        "layers": {layer.dxf.name: layer.dxf.color for layer in doc.layers},
        "entities": [],
        "inserts": [],
    }
    msp = doc.modelspace()
    for e in msp:
        if e.dxftype() == "INSERT":
            ins = {"block": e.dxf.name, "layer": e.dxf.layer, "insert": list(e.dxf.insert)[:2],
                   "attribs": {a.dxf.tag: entity_json(a) for a in e.attribs}, "entities": []}
            for v in e.virtual_entities():
                ins["entities"].append(entity_json(v))
            out["inserts"].append(ins)
        else:
            out["entities"].append(entity_json(e))
    ext = bbox.extents(msp)
    out["computed_extents"] = [list(ext.extmin)[:2], list(ext.extmax)[:2]] if ext.has_data else None
    json.dump(out, sys.stdout, indent=1)


if __name__ == "__main__":
    main()
