"""The fuzz harness itself: a crash, a hang or an untyped error in a case fails that case,
and the next case runs in a fresh worker."""

from __future__ import annotations

import harness
import pytest
from harness import Worker, check


@pytest.mark.parametrize(
    "action, words", [("crash", "crash"), ("raise", "untyped"), ("hang", "hang")]
)
def test_misbehaving_case_fails_and_the_run_goes_on(monkeypatch, action, words):
    monkeypatch.setattr(harness, "HANG_S", 3.0)
    w = Worker()
    try:
        with pytest.raises(AssertionError, match=words):
            check(w, {"family": "selftest", "action": action})
        assert check(w, {"family": "expr", "src": "x1 + 1", "context": "plant"}) == "ok"
        assert check(w, {"family": "expr", "src": "x1 +", "context": "plant"}) == "ConfigError"
    finally:
        w.close()
