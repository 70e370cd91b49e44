"""Peer implementations of the paper's closed loop, for benches/compare.py.

Each peer integrates the *same* loop as ``fuzzy_l1`` with ``integrator="rk4"`` (docs/MODEL.md §1–§3,
§5–§6): classical fixed-step RK4 at ``dt = 1e-5`` s, the fuzzy gain recomputed every
1 ms from the exact state and held in between, estimates clamped into their sets after
every step, and ``J = Σ e² + 1e-3 u²`` on the 0.01 s sample grid. They share no code with
``fuzzy_l1`` (the design quantities are recomputed here with scipy), so agreement of ``J``
on a short horizon to ~1e-6 relative shows the timings compare like with like.

* :mod:`peers.numpy_loop` — a plain Python/numpy loop, fixed gain or a pure-Python exact FLC;
* :mod:`peers.skfuzzy_loop` — the same loop with the FLC glued together from
  scikit-fuzzy (``trimf``, ``fmin``/``fmax``, ``defuzz(..., "centroid")``);
* :mod:`peers.numba_loop` — the whole loop (and an exact-centroid FLC) jitted with numba,
  if numba is installed (``numba_loop.AVAILABLE``).

Every peer's ``run(case, t_end, params=None, ...)`` returns a :class:`PeerResult`.
"""

from .common import PeerResult, design, paper_case

__all__ = ["PeerResult", "design", "paper_case"]
