"""The process that runs fuzz cases, one JSON line in, one JSON line out, so that a case
that crashes or hangs the interpreter is a failure of that case, not of the test run.

A reply is ``{"ok": true}``, ``{"typed": "OutOfRangeError"}`` (a ``FuzzyL1Error``) or
``{"untyped": "TypeError: ..."}`` (anything else: a bug).
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import sys

import numpy as np

import fuzzy_l1 as fl

expressions = importlib.import_module("fuzzy_l1.expressions")

#: Most ticks a fuzz case may simulate (keeps every case in the millisecond range).
MAX_TICKS = 20_000


def run_expr(case: dict) -> None:
    src, context = case["src"], case["context"]
    x = None if context == "reference" else [[0.3, -0.2, 0.1, 0.4]]
    expressions.evaluate(src, x=x, t=[0.0, 0.7], context=context)
    if context == "reference":
        expressions.rate(src)


def scenario_with(changes: dict) -> fl.Scenario:
    sc = fl.paper_scenario(1, t_end=0.05)
    parts: dict[str, dict] = {}
    top = {}
    for path, value in changes.items():
        if "." in path:
            part, name = path.split(".", 1)
            parts.setdefault(part, {})[name] = value
        else:
            top[path] = value
    for part, fields in parts.items():
        if part == "integrator":
            top[part] = fl.Integrator(kind="multirate", **fields)
        else:
            top[part] = dataclasses.replace(getattr(sc, part), **fields)
    return dataclasses.replace(sc, **top)


def run_scenario(case: dict) -> None:
    sc = scenario_with(case["changes"])
    if sc.model.n_ticks > MAX_TICKS:
        return
    fl.simulate(sc)
    rows = np.array([fl.PAPER_REFERENCE_PARAMS, case.get("row", fl.PAPER_REFERENCE_PARAMS)])
    fl.cost_batch(sc, rows, workers=case.get("workers", 1))


def run_selftest(case: dict) -> None:
    """Misbehaves on purpose, so that the harness's own checks can be tested."""
    import os
    import time

    action = case["action"]
    if action == "crash":
        os.abort()
    if action == "hang":
        time.sleep(3600)
    if action == "raise":
        raise TypeError("an untyped error")


def main() -> None:
    for line in sys.stdin:
        case = json.loads(line)
        try:
            {"expr": run_expr, "scenario": run_scenario, "selftest": run_selftest}[case["family"]](
                case
            )
            reply = {"ok": True}
        except fl.FuzzyL1Error as e:
            reply = {"typed": type(e).__name__}
        except Exception as e:  # noqa: BLE001 - reporting it is the point
            reply = {"untyped": f"{type(e).__name__}: {e}"[:500]}
        sys.stdout.write(json.dumps(reply) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
