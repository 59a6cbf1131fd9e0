"""Partial comet files read by dbdreader 0.6.3 and by `glider dbd export`, value for value.

Not a test dependency: run by hand in an environment with dbdreader (`pip install dbdreader`),
from the workspace root, after `cargo build -p glider-cli`:

    python crates/slocum-dbd/tests/reference/partial_files_dbdreader.py target/debug/glider

It cuts copies of the first comet flight and science files (after their last whole cycle, so
without the end tag, and inside a cycle), reads each sensor with both readers, and prints the
counts, whether the values agree, and for a cut cycle the value dbdreader gives against the
whole file's.
"""
import csv
import subprocess
import sys
import tempfile
from pathlib import Path

import dbdreader

DBD = Path("tests/data/comet-2016-174/dbd")
CACHE = str(DBD / "cache")
GLIDER = sys.argv[1] if len(sys.argv) > 1 else "target/debug/glider"
CASES = [  # file, bytes cut from the end, sensors
    ("comet-2016-174-05-000.dbd", 1, ["m_pitch", "m_battpos"]),
    ("comet-2016-174-05-000.dbd", 100, ["m_pitch", "m_pressure"]),
    ("comet-2016-174-05-000.ebd", 1, ["sci_water_pressure", "sci_water_temp"]),
    ("comet-2016-174-05-000.ebd", 57, ["sci_water_pressure", "sci_water_temp"]),
]


def ours(path, sensor):
    out = subprocess.run([GLIDER, "dbd", "export", str(path), "--cache-dir", CACHE, "--sensors", sensor],
                         capture_output=True, text=True, check=True)
    rows = [r for r in list(csv.reader(out.stdout.splitlines()))[1:] if r[1]]
    return [float(r[0]) for r in rows], [float(r[1]) for r in rows], out.stderr.strip()


with tempfile.TemporaryDirectory() as tmp:
    for name, cut, sensors in CASES:
        whole = DBD / name
        part = Path(tmp) / f"cut{cut}-{name}"
        part.write_bytes(whole.read_bytes()[:-cut])
        for s in sensors:
            t, v = dbdreader.DBD(str(part), cacheDir=CACHE).get(s)
            T, V = dbdreader.DBD(str(whole), cacheDir=CACHE).get(s)
            ot, ov, warning = ours(part, s)
            same = len(t) == len(ot) and all(a == b for a, b in zip(t, ot)) and all(a == b for a, b in zip(v, ov))
            line = f"{name} cut {cut} B, {s}: dbdreader {len(t)} values, ours {len(ot)}, identical {same}"
            if not same and len(t) == len(ot) + 1:
                agree = all(a == b for a, b in zip(t[:-1], ot)) and all(a == b for a, b in zip(v[:-1], ov))
                line += (f"; the first {len(ot)} identical: {agree}; dbdreader's extra (cut) cycle gives {v[-1]!r}, "
                         f"the whole file {V[len(t) - 1]!r} at that time")
            print(line)
        print("   ", warning)
