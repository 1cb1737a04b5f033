#!/usr/bin/env python3
"""The global layout search against the search it replaced, on real faces (issue 12 benchmark).

For a fixed selection of real part outlines of the cutting-and-packing library (the sets drawn in
mm), 3 to 6 round flat-40 cups with the sheet-steel defaults, objectives detach and hold, each
binary runs `holdfast optimize` on the same instance; the layout it writes is then evaluated by
`holdfast analyze --json` of the NEW binary (one model for both), which gives the worst vl_min
(detach) and the vacuum needed (hold). Prints one row per run and the medians; the ratio of the
objectives is old / new (above 1: the new search found a better layout).

Usage: benchmarks/global_search.py NEW_BINARY OLD_BINARY [PARTS] [--threads N] [--high-com]
                                    [--sets A,B,...]   (default ALBANO,MAO,SWIM,BALDACCI)
PARTS: how many faces (default 24), taken evenly from the sorted list. --high-com: the part's
centre of mass 80 mm off the face above its box centre (5 kg) instead of the defaults' sheet
(centroid, 1 mm off the face), so that the layout matters to the tilts and accelerations.
"""
import json, os, statistics, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))
lib = os.path.join(here, "..", "..", "shared", "parts", "or-datasets")
defaults = json.load(open(os.path.join(here, "..", "instances", "defaults", "sheet_steel_2mm.json")))


def vertices(path):
    lines = open(path, errors="replace").read().splitlines()
    return sum(1 for i in range(0, len(lines) - 1, 2) if lines[i].strip() == "10")


# Metres per drawing unit of each set (the library's README): DAGLI and SHIRTS in cm.
SCALE = {"ALBANO": 0.001, "MAO": 0.001, "SWIM": 0.001, "BALDACCI": 0.001, "DAGLI": 0.01,
         "SHIRTS": 0.01}


def scale_of(dxf):
    return SCALE[os.path.relpath(dxf, lib).split(os.sep)[0]]


def faces(count, sets):
    out = []
    for s in sets:
        for root, _, files in os.walk(os.path.join(lib, s)):
            out += [os.path.join(root, f) for f in files if f.endswith(".dxf")]
    out.sort()
    step = max(1, len(out) // count)
    return out[::step][:count]


def box_centre(path):
    lines = open(path, errors="replace").read().splitlines()
    xs, ys = [], []
    for i in range(0, len(lines) - 1, 2):
        code = lines[i].strip()
        if code == "10":
            xs.append(float(lines[i + 1]))
        elif code == "20":
            ys.append(float(lines[i + 1]))
    k = 0.5 * scale_of(path)
    return k * (min(xs) + max(xs)), k * (min(ys) + max(ys))


def instance(dxf, cups, objective, high_com):
    d = json.loads(json.dumps(defaults))
    d.pop("description", None)
    d["name"] = os.path.relpath(dxf, lib)
    if high_com:
        # A part whose centre of mass lies 80 mm off the face (a box or bracket held by its
        # face): tilts and accelerations then put moments on the cups and the layout matters.
        cx, cy = box_centre(dxf)
        for k in ("density", "areal_density", "thickness"):
            d["part"].pop(k, None)
        d["part"]["mass"] = 5.0
        d["part"]["com"] = [cx, cy, -0.08]
    d["part"]["face"] = {"dxf": os.path.abspath(dxf), "scale": scale_of(dxf), "ignore_layers": ["zone_"],
                         "subtract_holes": True}
    d["optimize"]["count"] = cups
    d["optimize"]["objective"] = objective
    return d


def run(binary, inst, work, threads):
    path = os.path.join(work, "inst.json")
    json.dump(inst, open(path, "w"))
    out = os.path.join(work, "out")
    subprocess.run(["rm", "-rf", out])
    t = time.monotonic()
    r = subprocess.run([binary, "optimize", path, "--out", out, "--threads", str(threads)],
                       capture_output=True, text=True)
    secs = time.monotonic() - t
    layout = os.path.join(out, "layout.json")
    if not os.path.exists(layout):
        return secs, None, None
    a = subprocess.run([new, "analyze", layout, "--json"], capture_output=True, text=True)
    doc = json.loads(a.stdout)
    return secs, doc["worst"]["vl_min"], doc["worst"]["vl_required"]


if __name__ == "__main__":
    new, old = sys.argv[1], sys.argv[2]
    count = int(sys.argv[3]) if len(sys.argv) > 3 and not sys.argv[3].startswith("--") else 24
    threads = int(sys.argv[sys.argv.index("--threads") + 1]) if "--threads" in sys.argv else 2
    high_com = "--high-com" in sys.argv
    work = tempfile.mkdtemp()
    rows = []
    print("face | vertices | cups | objective | old s | new s | old obj | new obj | old/new")
    sets = ["ALBANO", "MAO", "SWIM", "BALDACCI"]
    if "--sets" in sys.argv:
        sets = sys.argv[sys.argv.index("--sets") + 1].split(",")
    for dxf in faces(count, sets):
        nv = vertices(dxf)
        for cups in (3, 4, 5, 6):
            for objective in ("detach", "hold"):
                inst = instance(dxf, cups, objective, high_com)
                so, vo, ro = run(old, inst, work, threads)
                sn, vn, rn = run(new, inst, work, threads)
                key = 0 if objective == "detach" else 1
                o = (vo, ro)[key]
                n = (vn, rn)[key]
                ratio = o / n if (o is not None and n is not None and n > 0) else None
                rows.append((so, sn, o, n, ratio, objective))
                print(f"{os.path.relpath(dxf, lib)} | {nv} | {cups} | {objective} | {so:.2f} | {sn:.2f} | "
                      f"{o if o is None else round(o, 6)} | {n if n is None else round(n, 6)} | "
                      f"{'-' if ratio is None else round(ratio, 4)}", flush=True)
    for objective in ("detach", "hold"):
        r = [x for x in rows if x[5] == objective]
        both = [x[4] for x in r if x[4] is not None]
        print(f"{objective}: {len(r)} runs; median s/part old {statistics.median(x[0] for x in r):.3f}, "
              f"new {statistics.median(x[1] for x in r):.3f}; layouts found old "
              f"{sum(x[2] is not None for x in r)}, new {sum(x[3] is not None for x in r)}; "
              f"objective old/new median {statistics.median(both):.4f}, max {max(both):.4f}, "
              f"min {min(both):.4f}; new better by >0.5% in {sum(b > 1.005 for b in both)}, "
              f"worse by >0.5% in {sum(b < 1 / 1.005 for b in both)}")
