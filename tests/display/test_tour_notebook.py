"""examples/tour.ipynb: committed without outputs, and run from the first cell to the last
in a fresh kernel (nbclient with ipykernel), as a user would, showing the results' HTML."""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import pytest

import fuzzy_l1

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")
pytest.importorskip("control")

TOUR = Path(__file__).resolve().parents[2] / "examples" / "tour.ipynb"


def test_committed_notebook_has_no_outputs():
    nb = nbformat.read(TOUR, as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code
    for cell in code:
        assert cell.outputs == [] and cell.execution_count is None, cell.source[:40]


def _outputs(nb, source_end: str) -> list:
    (cell,) = [c for c in nb.cells if c.cell_type == "code" and c.source.endswith(source_end)]
    return cell.outputs


def test_tour_runs_in_a_fresh_kernel(tmp_path, monkeypatch):
    nb = nbformat.read(TOUR, as_version=4)
    # The kernel is this interpreter ("python" on PATH) importing this fuzzy_l1, with the
    # notebook's own matplotlib backend (the suite's Agg is for the suite only).
    package_root = str(Path(fuzzy_l1.__file__).resolve().parents[1])
    monkeypatch.setenv("PATH", os.path.dirname(sys.executable) + os.pathsep + os.environ["PATH"])
    paths = [package_root, *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(paths))
    monkeypatch.delenv("MPLBACKEND", raising=False)
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()  # raises CellExecutionError on the first failing cell
    for name in ("scenario", "fixed", "fuzzy", "tuned", "analysis"):
        (out,) = _outputs(nb, f"\n{name}")
        assert "text/html" in out["data"] and "text/plain" in out["data"], name
    printed = "".join(o.get("text", "") for o in _outputs(nb, 'rad/s")'))
    pm = re.findall(r"([0-9.]+) deg at ([0-9.]+) rad/s", printed)
    assert len(pm) == 2 and pm[0] == pm[1], printed  # python-control agrees with analyze()
    assert (tmp_path / "tour_tuned.fis").is_file()
