"""The examples of docs/python.md run as written, from the repository's root."""
import contextlib
import io
import os
import re

import pytest

from conftest import ROOT, exact_comet_copy

BLOCKS = re.findall(r"```python\n(.*?)```", (ROOT / "docs" / "python.md").read_text(), re.S)


def _run(code: str, tmp_path) -> str:
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        # The figure, when matplotlib is there, goes to a temporary folder.
        code = code.replace('"comet-u-vs-adcp.png"', repr(str(tmp_path / "comet-u-vs-adcp.png")))
        with contextlib.redirect_stdout(out):
            exec(compile(code, "docs/python.md", "exec"), {"__name__": "docs_example"})
    finally:
        os.chdir(cwd)
    return out.getvalue()


def test_the_worked_example_prints_the_reference_fit(tmp_path):
    text = _run(BLOCKS[0], tmp_path)
    if not exact_comet_copy():
        pytest.skip("the project's comet copy is the earlier 10-digit file: the example prints C_d0 = 0.14945 there")
    assert "C_d0 = 0.14963 +- " in text and "m_g  = 70.103 kg" in text


def test_the_dask_example_runs(tmp_path):
    text = _run(BLOCKS[1], tmp_path)
    assert "dive18" in text and "dive19" not in text
