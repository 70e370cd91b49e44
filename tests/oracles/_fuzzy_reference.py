"""Independent reference implementations of the paper FLC (docs/MODEL.md §3–§4), for the oracle
tests and the benchmark.

Nothing here uses the engine: the rule table, the input terms and the 9-parameter output
family are transcribed from docs/MODEL.md again, and each oracle builds the aggregated output
set its own way:

* :func:`skfuzzy_centroids` — scikit-fuzzy's ``trimf`` on a sampled output universe,
  pointwise ``max(min(level, term))`` and the trapezoid-rule centroid that
  ``skfuzzy.defuzz(..., "centroid")`` computes (vectorised over points here; checked
  against ``skfuzzy.defuzz`` itself in the tests);
* :func:`fuzzylite_engine` — a pyfuzzylite Mamdani engine (Minimum / Minimum / Maximum,
  ``Centroid(resolution)``, midpoint rule);
* :func:`skfuzzy_control_system` — the full ``skfuzzy.control`` pipeline;
* :func:`quad_centroid` — ``scipy.integrate.quad`` of the exact aggregated set, told every
  breakpoint.
"""

from __future__ import annotations

import itertools

import numpy as np

#: Term order used throughout (docs/MODEL.md §3).
LABELS = ("Z", "VS", "S", "L", "VL")

#: Input terms of both inputs (docs/MODEL.md §3), triangles ``[l, c, h]`` on ``[0, 1]``.
INPUT_TERMS = {
    "Z": (0.0, 0.0, 0.08),
    "VS": (0.0, 0.08, 0.25),
    "S": (0.08, 0.25, 0.5),
    "L": (0.25, 0.5, 1.0),
    "VL": (0.5, 1.0, 1.0),
}

#: Term peaks of the inputs, in ``LABELS`` order.
INPUT_PEAKS = (0.0, 0.08, 0.25, 0.5, 1.0)

#: docs/MODEL.md §3 Table 1 as printed: rows Δe, columns e, both in the order VL L S VS Z.
PRINTED_ORDER = ("VL", "L", "S", "VS", "Z")
PRINTED_TABLE = (
    ("VL", "VL", "VL", "VL", "L"),
    ("VL", "VL", "VL", "L", "S"),
    ("VL", "VL", "L", "S", "VS"),
    ("VL", "L", "S", "VS", "VS"),
    ("L", "S", "VS", "VS", "Z"),
)

#: ``RULES[(e_label, de_label)] = consequent``.
RULES = {
    (PRINTED_ORDER[j], PRINTED_ORDER[i]): PRINTED_TABLE[i][j] for i in range(5) for j in range(5)
}

#: Output universe (docs/MODEL.md §3).
Y_LO, Y_HI = 0.0, 12.0


def output_mfs(p) -> np.ndarray:
    """docs/MODEL.md §4: the five output triangles (rows Z, VS, S, L, VL) from the 9-vector
    ``[VL_c, VL_l, L_l, L_c, L_h, S_l, S_c, VS_l, VS_c]``."""
    vl_c, vl_l, l_l, l_c, l_h, s_l, s_c, vs_l, vs_c = (float(v) for v in p)
    return np.array(
        [
            [0.0, 0.0, s_l],
            [vs_l, vs_c, l_l],
            [s_l, s_c, vl_l],
            [l_l, l_c, l_h],
            [vl_l, vl_c, vl_c],
        ]
    )


def random_params(rng: np.random.Generator, bounds, n: int) -> np.ndarray:
    """``n`` 9-vectors uniform in the box ``bounds`` (shape (9, 2))."""
    b = np.asarray(bounds, dtype=float)
    return b[:, 0] + rng.random((n, 9)) * (b[:, 1] - b[:, 0])


def tri(x, abc) -> np.ndarray:
    """MATLAB ``trimf`` (vertical sides when ``l == c`` or ``c == h``), elementwise."""
    x = np.asarray(x, dtype=float)
    a, b, c = (float(v) for v in abc)
    y = np.zeros_like(x)
    if b > a:
        m = (x > a) & (x < b)
        y[m] = (x[m] - a) / (b - a)
    if c > b:
        m = (x > b) & (x < c)
        y[m] = (c - x[m]) / (c - b)
    y[x == b] = 1.0
    return y


def clip_levels(e, de, mf=tri) -> np.ndarray:
    """Clip level of each output term (``LABELS`` order) for inputs ``e``, ``de``
    (arrays of the same shape, already in ``[0, 1]``): rule strength ``min`` of the two
    memberships, level ``max`` over the rules sharing a consequent. ``mf(x, abc)`` is the
    membership function to use (default :func:`tri`). Shape ``(*e.shape, 5)``."""
    e = np.atleast_1d(np.asarray(e, dtype=float))
    de = np.atleast_1d(np.asarray(de, dtype=float))
    mu_e = {lab: mf(e.ravel(), INPUT_TERMS[lab]) for lab in LABELS}
    mu_de = {lab: mf(de.ravel(), INPUT_TERMS[lab]) for lab in LABELS}
    levels = np.zeros((e.size, 5))
    idx = {lab: k for k, lab in enumerate(LABELS)}
    for (le, lde), out in RULES.items():
        k = idx[out]
        levels[:, k] = np.maximum(levels[:, k], np.minimum(mu_e[le], mu_de[lde]))
    return levels.reshape(*e.shape, 5)


# --------------------------------------------------------------------------- quad


def aggregate(y: float, levels, mfs) -> float:
    """Exact ``mu(y) = max_k min(level_k, tri_k(y))`` at one point (0 outside [0, 12])."""
    if not (Y_LO <= y <= Y_HI):
        return 0.0
    best = 0.0
    for lev, (a, b, c) in zip(levels, mfs, strict=True):
        if lev <= 0.0:
            continue
        if y == b:
            m = 1.0
        elif a < y < b:
            m = (y - a) / (b - a)
        elif b < y < c:
            m = (c - y) / (c - b)
        else:
            m = 0.0
        best = max(best, min(lev, m))
    return best


def _edges(abc):
    """The sloped sides of a triangle as ``(x0, x1, slope, intercept)``."""
    a, b, c = abc
    out = []
    if b > a:
        s = 1.0 / (b - a)
        out.append((a, b, s, -a * s))
    if c > b:
        s = -1.0 / (c - b)
        out.append((b, c, s, -c * s))
    return out


def breakpoints(levels, mfs) -> np.ndarray:
    """Every point where the aggregated set can have a kink or a jump: the corners of
    each active term, where any sloped side crosses any active clip level, and where
    two sloped sides of different active terms cross. Strictly inside the universe."""
    active = [
        (float(lev), tuple(map(float, m))) for lev, m in zip(levels, mfs, strict=True) if lev > 0
    ]
    pts: list[float] = []
    lev_set = [lev for lev, _ in active]
    sides = []
    for _, m in active:
        pts.extend(m)
        for x0, x1, s, q in _edges(m):
            sides.append((x0, x1, s, q))
            for lev in lev_set:
                x = (lev - q) / s
                if x0 <= x <= x1:
                    pts.append(x)
    for (a0, a1, sa, qa), (b0, b1, sb, qb) in itertools.combinations(sides, 2):
        if sa != sb:
            x = (qb - qa) / (sa - sb)
            if max(a0, b0) <= x <= min(a1, b1):
                pts.append(x)
    arr = np.unique(np.array(pts, dtype=float))
    return arr[(arr > Y_LO) & (arr < Y_HI)]


def quad_centroid(levels, mfs) -> tuple[float, float, float]:
    """Centroid of the aggregated set by ``scipy.integrate.quad`` with every breakpoint
    passed as ``points``; returns ``(centroid, area, abs_error_estimate_of_area)``."""
    from scipy.integrate import quad

    pts = breakpoints(levels, mfs)
    opts = {"points": pts, "limit": 4 * len(pts) + 50, "epsabs": 1e-15, "epsrel": 1e-13}
    area, err_a = quad(lambda y: aggregate(y, levels, mfs), Y_LO, Y_HI, **opts)
    moment, _ = quad(lambda y: y * aggregate(y, levels, mfs), Y_LO, Y_HI, **opts)
    return moment / area, area, err_a


# ---------------------------------------------------------------------- skfuzzy


def skfuzzy_term_table(mfs, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The output universe ``linspace(0, 12, n)`` and ``skfuzzy.trimf`` of each term on
    it, shape ``(5, n)``."""
    import skfuzzy

    y = np.linspace(Y_LO, Y_HI, n)
    return y, np.stack([skfuzzy.trimf(y, m) for m in mfs])


def trapezoid_centroid(y: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """``skfuzzy.defuzz(y, mu, 'centroid')`` row-wise: the exact centroid of the linear
    interpolant of the samples ``mu[..., :]`` on ``y``."""
    x1, x2 = y[:-1], y[1:]
    h = x2 - x1
    y1, y2 = mu[..., :-1], mu[..., 1:]
    area = 0.5 * h * (y1 + y2)
    moment = h / 6.0 * (x1 * (2 * y1 + y2) + x2 * (y1 + 2 * y2))
    return moment.sum(-1) / area.sum(-1)


def skfuzzy_centroids(params, points, n: int, chunk: int = 64) -> np.ndarray:
    """Paper FLC outputs at ``points`` (shape (m, 2)) the scikit-fuzzy way on an ``n``-point
    output universe: input memberships by ``skfuzzy.trimf``, aggregate sampled on the
    universe, trapezoid-rule centroid. NaN where nothing fires."""
    import skfuzzy

    pts = np.clip(np.asarray(points, dtype=float), 0.0, 1.0)
    levels = clip_levels(pts[:, 0], pts[:, 1], mf=skfuzzy.trimf)
    y, table = skfuzzy_term_table(output_mfs(params), n)
    out = np.empty(len(pts))
    for s in range(0, len(pts), chunk):
        lv = levels[s : s + chunk]
        agg = np.max(np.minimum(lv[:, :, None], table[None]), axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            out[s : s + chunk] = trapezoid_centroid(y, agg)
    return out


def skfuzzy_control_system(params, n: int):
    """The paper FLC as a ``skfuzzy.control`` system with an ``n``-point output universe
    (inputs on a 0.001 grid holding every input breakpoint). Returns the
    ``ControlSystemSimulation``."""
    import skfuzzy
    from skfuzzy import control as ctrl

    xin = np.round(np.linspace(0.0, 1.0, 1001), 12)
    e = ctrl.Antecedent(xin, "e")
    de = ctrl.Antecedent(xin, "de")
    k = ctrl.Consequent(np.linspace(Y_LO, Y_HI, n), "k", defuzzify_method="centroid")
    for lab in LABELS:
        e[lab] = skfuzzy.trimf(xin, INPUT_TERMS[lab])
        de[lab] = skfuzzy.trimf(xin, INPUT_TERMS[lab])
    for lab, m in zip(LABELS, output_mfs(params), strict=True):
        k[lab] = skfuzzy.trimf(k.universe, m)
    rules = [ctrl.Rule(e[a] & de[b], k[c]) for (a, b), c in RULES.items()]
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))


# -------------------------------------------------------------------- fuzzylite


def fuzzylite_engine(params, resolution: int):
    """The paper FLC as a pyfuzzylite engine: AND Minimum, implication Minimum,
    aggregation Maximum, ``Centroid(resolution)`` (midpoint rule on ``resolution``
    cells of [0, 12])."""
    import fuzzylite as fl

    def terms(mfs):
        return [fl.Triangle(lab, *map(float, m)) for lab, m in zip(LABELS, mfs, strict=True)]

    ins = [INPUT_TERMS[lab] for lab in LABELS]
    e = fl.InputVariable("e", minimum=0.0, maximum=1.0, terms=terms(ins))
    de = fl.InputVariable("de", minimum=0.0, maximum=1.0, terms=terms(ins))
    k = fl.OutputVariable(
        "k",
        minimum=Y_LO,
        maximum=Y_HI,
        lock_range=False,
        aggregation=fl.Maximum(),
        defuzzifier=fl.Centroid(resolution),
        terms=terms(output_mfs(params)),
    )
    rules = [
        fl.Rule.create(f"if e is {a} and de is {b} then k is {c}") for (a, b), c in RULES.items()
    ]
    block = fl.RuleBlock(
        "rules",
        conjunction=fl.Minimum(),
        disjunction=None,
        implication=fl.Minimum(),
        activation=fl.General(),
        rules=rules,
    )
    return fl.Engine(
        "paper_flc", input_variables=[e, de], output_variables=[k], rule_blocks=[block]
    )


def fuzzylite_evaluate(engine, points) -> np.ndarray:
    """Vectorised evaluation of a two-input pyfuzzylite engine at ``points`` (m, 2)."""
    pts = np.asarray(points, dtype=float)
    engine.input_variables[0].value = pts[:, 0]
    engine.input_variables[1].value = pts[:, 1]
    engine.process()
    return np.atleast_1d(np.asarray(engine.output_variables[0].value, dtype=float))
