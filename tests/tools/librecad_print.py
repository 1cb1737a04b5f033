#!/usr/bin/python3
"""Opens a DXF in LibreCAD (its console printer `librecad dxf2pdf`, headless through Qt's
offscreen platform) and prints JSON: whether LibreCAD finished, the PDF's size and the number of
path operators (moveto, lineto, curveto, rectangle) in its content streams: what it drew.

usage: librecad_print.py FILE.dxf OUT_DIR
"""
import json
import os
import re
import subprocess
import sys
import zlib


def main():
    dxf, out_dir = sys.argv[1], sys.argv[2]
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", XDG_RUNTIME_DIR=out_dir)
    try:
        run = subprocess.run(["librecad", "dxf2pdf", "-a", "-t", out_dir, dxf], env=env,
                             capture_output=True, text=True, timeout=120)
        finished = run.returncode == 0 and "DONE" in run.stdout + run.stderr
    except subprocess.TimeoutExpired:  # LibreCAD waits forever on a file it cannot read
        finished = False
    pdf = os.path.join(out_dir, os.path.splitext(os.path.basename(dxf))[0] + ".pdf")
    ops = 0
    size = os.path.getsize(pdf) if os.path.exists(pdf) else 0
    if size:
        data = open(pdf, "rb").read()
        for stream in re.findall(rb"stream\r?\n(.*?)\r?\nendstream", data, re.S):
            try:
                stream = zlib.decompress(stream)
            except zlib.error:
                pass
            ops += len(re.findall(rb"\s(?:m|l|c|re)\s", stream))
    json.dump({"finished": finished, "pdf_bytes": size, "path_operators": ops}, sys.stdout)


if __name__ == "__main__":
    main()
