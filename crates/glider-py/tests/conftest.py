"""Shared paths and the `glider` binary for comparisons (GLIDER_BIN, else the workspace's
target/release or target/debug build, else None: those comparisons then use committed
fixtures or are skipped with the reason)."""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
PARAMS = ROOT / "params" / "report-glider.toml"
PULSES = ROOT / "examples" / "pulses.csv"
# The project's copy of the comet log (crates/glider-flight/tests/data/comet-2016-174, with its
# LICENSE and provenance README).
COMET = ROOT / "crates" / "glider-flight" / "tests" / "data" / "comet-2016-174" / "comet-2016-174.csv"
COMET_REFERENCE = dict(
    fit=("cd0", "mg"), min_depth=10, max_depth=35, rho0=1004, set={"ah": 3.8, "cd1": 10.5},
    initial={"mg": 70, "vg": 0.0697211155, "cd0": 0.15},
)
COMET_FLAGS = [
    "--fit", "cd0,mg", "--min-depth", "10", "--max-depth", "35", "--rho0", "1004",
    "--set", "ah=3.8,cd1=10.5", "--initial", "mg=70,vg=0.0697211155,cd0=0.15",
]


def _binary() -> Path | None:
    env = os.environ.get("GLIDER_BIN")
    if env:
        return Path(env)
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "glider"
        if p.exists():
            return p
    return None


GLIDER = _binary()


def run_glider(*args: str) -> subprocess.CompletedProcess:
    """Runs the `glider` binary (skips the test when there is none)."""
    if GLIDER is None:
        pytest.skip("no glider binary (set GLIDER_BIN or cargo build -p glider-cli)")
    return subprocess.run([str(GLIDER), *args], capture_output=True, text=True, check=False)


def glider_json(*args: str) -> dict:
    """The JSON the `glider` binary prints."""
    out = run_glider(*args, "--json")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def glider_error(*args: str) -> str:
    """The one-line error of a failing `glider` command, without its `error: ` prefix."""
    out = run_glider(*args)
    assert out.returncode != 0
    line = out.stderr.strip()
    assert "\n" not in line
    assert line.startswith("error: ")
    return line[len("error: "):]


def read_exact(path) -> "pd.DataFrame":
    """A CSV as a DataFrame with the file's numbers exactly (pandas 3 parses them so by
    default; earlier versions need float_precision="round_trip")."""
    import pandas as pd

    if int(pd.__version__.split(".")[0]) >= 3:
        return pd.read_csv(path)
    return pd.read_csv(path, float_precision="round_trip")


def exact_comet_copy() -> bool:
    """Whether the project's comet copy is the exact-time file (times with their fractions):
    the earlier copy printed 10 significant digits, rounding times to whole seconds."""
    with open(COMET) as f:
        f.readline()
        return "." in f.readline().split(",")[0]
