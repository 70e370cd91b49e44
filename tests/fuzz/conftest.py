"""Shared fixtures of the fuzz suite: one worker process per test module, and the count
of cases each test ran (printed at the end, for docs/RELIABILITY.md)."""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from harness import Worker  # noqa: E402

OUTCOMES: Counter = Counter()


@pytest.fixture(scope="module")
def worker():
    w = Worker()
    yield w
    w.close()


def pytest_terminal_summary(terminalreporter):
    if OUTCOMES:
        total = sum(OUTCOMES.values())
        shown = ", ".join(f"{k}: {v}" for k, v in OUTCOMES.most_common())
        terminalreporter.write_line(f"fuzz cases: {total} ({shown})")
