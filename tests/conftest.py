"""Shared set-up of the test suite.

The folders mirror the package's layers: ``model/`` (scenario, reference, expressions,
fuzzy systems, kinds), ``simulation/`` (the closed loop, adaptation, integrators),
``plotting/``, ``io/`` (scenario and experiment files), ``tune/`` (swarm and driver),
``app/`` (command line, paper reproduction), ``interop/`` (``.fis`` and ``.fll`` files,
python-control systems), ``display/`` (the notebook display, ``examples/tour.ipynb``)
and ``oracles/`` (the core against independent implementations). Test-only helper
modules (``oracles/_fuzzy_reference.py``, ``oracles/reference_loop.py``,
``tune/_objectives.py``, ``interop/_interop_systems.py``,
``simulation/_random_plants.py``) and the benchmark peers are
importable by name through pytest's ``pythonpath`` setting in pyproject.toml.
"""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest
from hypothesis import settings

#: The repository root (examples/, benches/, docs/ hang off it).
ROOT = Path(__file__).resolve().parents[1]

# Figures render off-screen, also in the subprocesses the CLI and example tests start.
os.environ.setdefault("MPLBACKEND", "Agg")

# A run started in the background by a non-interactive shell inherits SIGINT ignored, and
# every child process would too; the Ctrl-C tests send it to children. Catching it here
# (Python's own handler) makes exec reset it to the default in each child.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


# Property tests in CI run a fixed, derandomised set of examples with no example database,
# so a run is reproducible and a case saved by an earlier run on the same machine cannot
# make it fail. `.ci/run` selects the profile by FUZZY_L1_HYPOTHESIS_PROFILE=ci; `CI=true`
# (set by the common CI services) selects it too. Locally the default profile explores.
settings.register_profile("ci", derandomize=True, database=None, print_blob=True)
_PROFILE = os.environ.get("FUZZY_L1_HYPOTHESIS_PROFILE") or (
    "ci" if os.environ.get("CI", "").lower() == "true" else "default"
)
settings.load_profile(_PROFILE)


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The repository root."""
    return ROOT


@pytest.fixture(scope="session")
def examples_dir() -> Path:
    """``examples/``: the scripts and scenario files shipped with the project."""
    return ROOT / "examples"
