"""Valid membership sets by construction: every shape's repair sends every point of its
box to a set the engine accepts, inside the universe, and is the identity on valid sets
(so it reaches every valid set of the box)."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzy_l1 import FuzzyGain, FuzzyRule, FuzzyVariable, Term
from fuzzy_l1._model.fuzzy_gain import TERM_KINDS
from fuzzy_l1._tune.repair import ROLES, check_param_bounds, repair
from fuzzy_l1.errors import OutOfRangeError

UNIVERSE = (-2.0, 3.0)
N_POINTS = 10_000


def _box(kind: str) -> np.ndarray:
    """Bounds of each parameter by its role: positions over the universe, scales over
    (0.05, 2], slopes over [-8, 8], levels over [0, 1]."""
    role_box = {
        "position": UNIVERSE,
        "scale": (0.05, 2.0),
        "slope": (-8.0, 8.0),
        "level": (0.0, 1.0),
    }
    return np.array([role_box[r] for r in ROLES[kind].roles])


def _accepted(kind: str, params: tuple[float, ...]) -> bool:
    """Whether the engine builds a system with this set (its own validation)."""
    var = FuzzyVariable("x", UNIVERSE, (Term("t", kind, params),))
    out = FuzzyVariable("y", (0.0, 1.0), (Term("o", "triangle", (0.0, 0.5, 1.0)),))
    try:
        FuzzyGain([var], out, [FuzzyRule(("t",), "o")])
    except ValueError:
        return False
    return True


def test_every_kind_of_the_engine_has_roles():
    assert set(ROLES) == set(TERM_KINDS)


@pytest.mark.parametrize("kind", sorted(ROLES))
def test_box_points_map_to_valid_sets_in_the_universe(kind):
    rng = np.random.default_rng(hash(kind) % 2**32)
    box = _box(kind)
    pts = box[:, 0] + rng.random((N_POINTS, len(box))) * (box[:, 1] - box[:, 0])
    # The box's edges and ties too: a PSO clips to the bounds, so they are common.
    pts[:200] = box[:, 0]
    pts[200:400] = box[:, 1]
    pts[400:600, :] = pts[400:600, :1]  # all equal (ties), where roles allow it
    pts = np.clip(pts, box[:, 0], box[:, 1])
    roles = ROLES[kind].roles
    for p in pts:
        q = repair(kind, p, UNIVERSE)
        for r, v in zip(roles, q, strict=True):
            if r == "position":
                assert UNIVERSE[0] <= v <= UNIVERSE[1]
        assert _valid_fast(kind, q), (kind, p, q)
    # The engine's own check on a sample (building a system per point is slower).
    assert all(_accepted(kind, repair(kind, p, UNIVERSE)) for p in pts[::50])


def _valid_fast(kind: str, q: tuple[float, ...]) -> bool:
    """The engine's rules for each shape, restated (checked against the engine above)."""
    if kind in ("triangle", "trapezoid"):
        return all(a <= b for a, b in zip(q, q[1:], strict=False)) and q[0] < q[-1]
    if kind == "pimf":
        return q[0] < q[1] <= q[2] < q[3]
    if kind in ("smf", "zmf"):
        return q[0] < q[1]
    if kind == "gaussian":
        return q[1] > 0
    if kind == "gauss2mf":
        return q[0] > 0 and q[2] > 0
    if kind == "gbellmf":
        return q[0] != 0 and q[1] > 0
    if kind == "constant":
        return 0 <= q[0] <= 1
    return True


@pytest.mark.parametrize("kind", sorted(ROLES))
def test_repair_is_the_identity_on_valid_sets(kind):
    """Onto: a valid set of the box is its own preimage."""
    rng = np.random.default_rng(7)
    box = _box(kind)
    hits = 0
    for _ in range(2000):
        p = box[:, 0] + rng.random(len(box)) * (box[:, 1] - box[:, 0])
        if ROLES[kind].ordered:
            p = np.sort(p)
        q = tuple(float(v) for v in p)
        if _valid_fast(kind, q):
            hits += 1
            assert repair(kind, q, UNIVERSE) == q
    assert hits > 1000


def test_ties_are_separated_inside_the_universe():
    assert repair("triangle", (3.0, 3.0, 3.0), UNIVERSE)[0] < 3.0
    lo = repair("triangle", (-2.0, -2.0, -2.0), UNIVERSE)
    assert lo[0] == -2.0 and lo[2] > -2.0
    q = repair("pimf", (3.0, 3.0, 3.0, 3.0), UNIVERSE)
    assert q[0] < q[1] <= q[2] < q[3] == 3.0
    assert repair("trapezoid", (1.0, 0.0, 2.0, 0.5), UNIVERSE) == (0.0, 0.5, 1.0, 2.0)


@pytest.mark.parametrize(
    ("kind", "index", "low", "high", "match"),
    [
        ("triangle", 0, -3.0, 1.0, "outside the universe"),
        ("gaussian", 1, 0.0, 1.0, "above 0"),
        ("constant", 0, 0.5, 1.5, r"\[0, 1\]"),
    ],
)
def test_bounds_outside_a_role_are_refused(kind, index, low, high, match):
    with pytest.raises(OutOfRangeError, match=match) as e:
        check_param_bounds(kind, index, low, high, UNIVERSE, "gain.x")
    assert e.value.field == "gain.x"
