"""Times the design analysis against the same quantities through python-control.

For the reference loop of paper case 3 (k = 18, ω = 1) and a 100 k × 3 ω grid:
fuzzy_l1's L1-norm bracket and margins versus python-control's ``impulse_response`` with
trapezoidal quadrature (at the step that reaches 1e-4 relative) and ``stability_margins``.

    python benches/analysis_compare.py [--grid-points 10]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import fuzzy_l1
from fuzzy_l1 import _core


def best_of(fn, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def control_point(model, k: float, omega: float):
    import control
    from scipy.integrate import trapezoid

    d = _core.reference_loop(model, k, omega, "model")
    a, bf, cx = (np.asarray(d[key], float) for key in ("a_closed", "b_f", "c_x"))
    eig = np.linalg.eigvals(a)
    t = np.arange(0.0, 30.0 / -eig.real.max(), 0.02 / abs(eig).max())
    sys = control.ss(a, bf[:, None], cx, np.zeros((cx.shape[0], 1)))
    y = np.atleast_2d(np.squeeze(control.impulse_response(sys, T=t).outputs))
    l1 = max(trapezoid(np.abs(row), t) for row in y)
    loop = control.ss(
        np.asarray(d["a_open"]),
        np.asarray(d["b_open"])[:, None],
        -np.asarray(d["c_open"])[None, :],
        [[0.0]],
    )
    return l1, control.stability_margins(loop)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid-points", type=int, default=10, help="k values timed via control")
    args = ap.parse_args()
    sc = fuzzy_l1.paper_scenario(3)
    ks = np.linspace(0.5, 20.3, 100)
    omegas = [0.1, 1.0, 10.0]

    ours_point = best_of(
        lambda: fuzzy_l1.analyze(sc, k=[18.0], omega=[1.0], check_lipschitz=False), 20
    )
    theirs_point = best_of(lambda: control_point(sc.model, 18.0, 1.0), 3)
    ours_grid = best_of(lambda: fuzzy_l1.analyze(sc, k=ks, omega=omegas, check_lipschitz=False))
    sub = ks[:: max(1, len(ks) // args.grid_points)]

    def their_grid():
        for k in sub:
            for w in omegas:
                d = fuzzy_l1.analyze(sc, k=[k], omega=[w], check_lipschitz=False)
                if d.hurwitz[0, 0]:
                    control_point(sc.model, k, w)

    theirs_grid = best_of(their_grid, 1) * len(ks) / len(sub)
    print(
        f"one point (L1 bracket + margins), case 3 k=18: fuzzy_l1 {ours_point * 1e3:.3f} ms, "
        f"python-control {theirs_point * 1e3:.1f} ms ({theirs_point / ours_point:.0f}x)"
    )
    print(
        f"grid 100 k x 3 omega: fuzzy_l1 {ours_grid * 1e3:.1f} ms, python-control "
        f"~{theirs_grid:.2f} s (extrapolated from {len(sub)} k values)"
    )


if __name__ == "__main__":
    main()
