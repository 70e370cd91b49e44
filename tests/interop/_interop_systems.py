"""Random Mamdani systems covering every shape, operator and rule feature the file
formats carry, for the interop tests."""

from __future__ import annotations

import numpy as np

from fuzzy_l1 import FuzzyGain, FuzzyRule, FuzzyVariable, Term

SHAPES = (
    "triangle",
    "trapezoid",
    "gaussian",
    "gauss2mf",
    "gbellmf",
    "sigmf",
    "dsigmf",
    "psigmf",
    "smf",
    "zmf",
    "pimf",
    "constant",
)
DEFUZZIFIERS = ("centroid", "bisector", "mom", "som", "lom")
AGGREGATIONS = ("max", "unbounded_sum", "probor")


def random_params(rng, kind: str, lo: float, hi: float, octave: bool = False) -> tuple:
    """Valid parameters of ``kind`` on ``[lo, hi]``; with ``octave`` only what GNU
    Octave's toolkit accepts and evaluates as MATLAB does (strict orders, integer bell
    slopes, dsigmf with f1 >= f2)."""
    w = hi - lo

    def pts(n):
        while True:
            p = np.sort(rng.uniform(lo - 0.1 * w, hi + 0.1 * w, n))
            if np.all(np.diff(p) > 1e-3 * w):
                return [float(v) for v in p]

    if kind == "triangle":
        p = pts(3)
        if not octave and rng.random() < 0.3:
            p[1] = p[0] if rng.random() < 0.5 else p[2]  # a vertical side
        return tuple(p)
    if kind == "trapezoid":
        p = pts(4)
        if not octave and rng.random() < 0.3:
            p[1] = p[0]
        return tuple(p)
    if kind == "gaussian":
        return (float(rng.uniform(lo, hi)), float(rng.uniform(0.05, 0.4) * w))
    if kind == "gauss2mf":
        c = pts(2)
        return (float(rng.uniform(0.05, 0.3) * w), c[0], float(rng.uniform(0.05, 0.3) * w), c[1])
    if kind == "gbellmf":
        b = float(rng.integers(1, 4)) if octave else float(rng.uniform(0.5, 3.0))
        return (float(rng.uniform(0.1, 0.4) * w), b, float(rng.uniform(lo, hi)))
    if kind == "sigmf":
        a = float(rng.choice([-1, 1]) * rng.uniform(2, 20) / w)
        return (a, float(rng.uniform(lo, hi)))
    if kind in ("dsigmf", "psigmf"):
        c = pts(2)
        a1 = float(rng.uniform(4, 20) / w)
        if kind == "dsigmf":
            a2 = a1 if octave else float(rng.uniform(4, 20) / w)
            return (a1, c[0], a2, c[1])
        return (a1, c[0], -float(rng.uniform(4, 20) / w), c[1])
    if kind in ("smf", "zmf"):
        return tuple(pts(2))
    if kind == "pimf":
        return tuple(pts(4))
    return (float(rng.uniform(0.2, 1.0)),)


def random_gain(seed: int, octave: bool = False, shapes=SHAPES) -> FuzzyGain:
    """A random system: 1-3 inputs, 2-4 terms each, AND/OR rules with NOT terms,
    don't-care inputs and weights, random operators and defuzzifier."""
    rng = np.random.default_rng(seed)
    n_in = int(rng.integers(1, 4))

    def variable(name):
        lo = float(rng.uniform(-2, 1))
        hi = lo + float(rng.uniform(0.5, 5))
        n = int(rng.integers(2, 5))
        terms = []
        for j in range(n):
            kind = str(rng.choice(shapes))
            if octave and kind == "constant":
                kind = "triangle"  # Octave's constant is a Sugeno output only
            terms.append(Term(f"t{j}", kind, random_params(rng, kind, lo, hi, octave)))
        return FuzzyVariable(name, (lo, hi), tuple(terms))

    inputs = [variable(f"x{i}") for i in range(n_in)]
    out = variable("y")
    rules = []
    for _ in range(int(rng.integers(2, 8))):
        ante = [
            None if (n_in > 1 and rng.random() < 0.2) else str(rng.choice(v.labels)) for v in inputs
        ]
        if all(a is None for a in ante):
            ante[0] = inputs[0].labels[0]
        rules.append(
            FuzzyRule(
                tuple(ante),
                str(rng.choice(out.labels)),
                float(rng.choice([1.0, rng.uniform(0.1, 1.0)])),
                str(rng.choice(["and", "or"])),
                tuple(bool(rng.random() < 0.2) for _ in range(n_in)),
            )
        )
    return FuzzyGain(
        inputs,
        out,
        rules,
        and_op=str(rng.choice(["min", "product"])),
        or_op=str(rng.choice(["max", "probor"])),
        implication=str(rng.choice(["min", "product"])),
        aggregation=str(rng.choice(AGGREGATIONS)),
        defuzzifier=str(rng.choice(DEFUZZIFIERS)),
        resolution=int(rng.choice([501, 1001, 2001])),
    )


def sample_points(gain: FuzzyGain, n: int, seed: int = 0) -> np.ndarray:
    """``n`` points inside the input universes, shape ``(n, n_inputs)``."""
    rng = np.random.default_rng(seed)
    cols = [rng.uniform(*v.universe, n) for v in gain.inputs]
    return np.column_stack(cols)
