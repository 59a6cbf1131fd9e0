"""Every sensor of every Slocum file in a folder, read by dbdreader and by `glider dbd export`.

Not a test dependency, and no file is vendored: run by hand where dbdreader is installed, on any
folder of real files with its cache folder (e.g. dbdreader's own test data, which its source
distribution carries under dbdreader/data and is GPL-3), after `cargo build -p glider-cli`:

    python crates/slocum-dbd/tests/reference/every_file_dbdreader.py target/debug/glider DATA CACHE

Per file: how many sensors both readers read, how many agree value for value (times and values
identical), the first disagreement, and what each reader says of a file it refuses.
"""
import csv
import io
import subprocess
import sys
from pathlib import Path

import dbdreader

glider, folder, cache = sys.argv[1], Path(sys.argv[2]), sys.argv[3]
KINDS = {"dbd", "ebd", "sbd", "tbd", "mbd", "nbd", "dcd", "ecd", "scd", "tcd", "mcd", "ncd"}


def ours(path, sensors):
    out = subprocess.run([glider, "dbd", "export", str(path), "--cache-dir", cache, "--sensors", ",".join(sensors)],
                         capture_output=True, text=True)
    if out.returncode != 0:
        return None, out.stderr.strip()
    rows = list(csv.reader(io.StringIO(out.stdout)))
    names = rows[0][1:]
    cols = {n: ([], []) for n in names}
    for r in rows[1:]:
        for k, n in enumerate(names):
            if r[k + 1] != "":
                cols[n][0].append(float(r[0]))
                cols[n][1].append(float(r[k + 1]))
    return cols, out.stderr.strip()


for path in sorted(p for p in folder.iterdir() if p.suffix[1:].lower() in KINDS):
    try:
        d = dbdreader.DBD(str(path), cacheDir=cache)
        names = d.parameterNames
    except Exception as e:  # noqa: BLE001 - report whatever dbdreader says
        o, err = ours(path, ["m_present_time"])
        print(f"{path.name}: dbdreader refuses ({type(e).__name__}: {e}); ours: {err or 'reads it'}")
        continue
    cols, warning = ours(path, names)
    if cols is None:
        print(f"{path.name}: dbdreader reads {len(names)} sensors; ours refuses: {warning}")
        continue
    same, first_bad, empty, failed = 0, None, 0, None
    for n in names:
        try:
            t, v = d.get(n)
        except Exception as e:  # noqa: BLE001 - a sensor without values, or a file it cannot read
            t, v = [], []
            if "no valid" not in str(e).lower() and failed is None:
                failed = f"{type(e).__name__}: {e}"
        # dbdreader returns a NaN the glider wrote as a value; the CSV's empty cell is no value.
        keep = [k for k in range(len(v)) if v[k] == v[k]]
        t, v = [t[k] for k in keep], [v[k] for k in keep]
        if len(t) == 0:
            empty += 1
        ot, ov = cols.get(n, ([], []))
        if len(t) == len(ot) and all(a == b for a, b in zip(t, ot)) and all(
                a == b or (a != a and b != b) for a, b in zip(v, ov)):
            same += 1
        elif first_bad is None:
            first_bad = f"{n}: dbdreader {len(t)} values, ours {len(ot)}"
    if failed is not None:
        print(f"{path.name}: dbdreader opens it but cannot read its data ({failed}); ours reads "
              f"{sum(1 for c in cols.values() if c[0])} sensors with values; {warning}")
        continue
    note = f"; {warning}" if warning else ""
    print(f"{path.name}: {same} of {len(names)} sensors identical ({empty} without values)"
          + (f"; first difference {first_bad}" if first_bad else "") + note)
