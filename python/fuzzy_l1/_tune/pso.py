"""Particle swarm optimisation as an ask/tell object (Abido 2002 variant).

The swarm minimises a cost over a box ``lb <= x <= ub`` in ``D`` dimensions with ``N``
particles. Each :meth:`ParticleSwarm.tell` first updates the personal and global bests
from the costs of the positions returned by :meth:`ParticleSwarm.ask`, then moves the
swarm, for particle ``i`` and dimension ``j``::

    v <- w_t v + c1 r1 (pbest - x) + c2 r2 (gbest - x)     r1, r2 ~ U(0, 1) per i, j, t
    v <- clip(v, -v_max, v_max)                           v_max = (ub - lb) / vmax_divisor
    x <- x + v
    x <- clip(x, lb, ub); v_j <- 0 where x_j was clamped

with the inertia ``w_t = w0 * inertia_decay**t`` (``t`` counts velocity updates from 0).
This is the geometric decay of Abido (2002), not pyswarms' ``exp_decay``.

All randomness comes from one :class:`numpy.random.Generator`, drawn in a fixed order:
initial positions ``(N, D)``, initial velocities ``(N, D)``, then per generation ``r1``
and ``r2`` as ``(N, D)`` arrays. The trajectory therefore depends only on the seed and on
the costs told, never on how or where the costs were computed.
"""

from __future__ import annotations

import math
from numbers import Integral
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, check_bounds, check_int, check_real, real_array
from .._jsonable import from_tagged, to_jsonable
from .._limits import MAX_PARTICLES, MAX_SWARM_SIZE
from ..errors import ConfigError, NonFiniteError, OutOfRangeError, ShapeError

__all__ = ["STATE_VERSION", "ParticleSwarm"]

#: Version of the dict layout produced by :attr:`ParticleSwarm.state`.
STATE_VERSION = 1

#: The bit generators a stored state may name (numpy's own).
_BIT_GENERATORS = ("PCG64", "PCG64DXSM", "MT19937", "Philox", "SFC64")


def check_swarm_size(n_particles: int, dims: int, field: str = "n_particles") -> None:
    """Refuse a swarm of more than ``MAX_SWARM_SIZE`` numbers per position array."""
    if n_particles * dims > MAX_SWARM_SIZE:
        raise OutOfRangeError(
            f"{field}: {n_particles} particles x {dims} dimensions is over the limit of "
            f"{MAX_SWARM_SIZE} numbers per swarm array",
            field,
        )


def make_rng(rng: int | np.random.Generator | None, field: str = "rng") -> np.random.Generator:
    """Turn a seed, a Generator (used as is, not copied) or ``None`` into a Generator."""
    if rng is None or isinstance(rng, np.random.Generator):
        return np.random.default_rng(rng)
    if isinstance(rng, bool) or not isinstance(rng, Integral):
        raise ConfigError(f"{field} must be an int seed, a numpy Generator or None", field)
    if rng < 0:
        raise OutOfRangeError(f"{field} seed must be >= 0, got {rng!r}", field)
    return np.random.default_rng(int(rng))


def _floats_or_none(a: FloatArray) -> list[float | None]:
    # +inf (pbest before the first tell) is not valid strict JSON; store it as None.
    return [float(v) if math.isfinite(v) else None for v in a.tolist()]


class ParticleSwarm:
    """A particle swarm over a box, driven by :meth:`ask` / :meth:`tell`.

    Parameters
    ----------
    bounds
        ``(D, 2)`` array-like of ``[lb, ub]`` per dimension, ``lb < ub``, finite.
    n_particles
        Population size ``N >= 2``.
    w0, inertia_decay
        Inertia ``w_t = w0 * inertia_decay**t``; ``w0 >= 0``, ``0 < inertia_decay <= 1``.
    c1, c2
        Cognitive and social acceleration constants, ``>= 0``.
    vmax_divisor
        ``lambda > 0`` in ``v_max = (ub - lb) / lambda``.
    rng
        An int seed, a :class:`numpy.random.Generator` (used and advanced in place), or
        ``None`` for fresh OS entropy.

    Attributes
    ----------
    iteration : int
        Number of :meth:`tell` calls so far.
    positions, velocities : ndarray, shape (N, D)
        Current swarm (``positions`` is what the next :meth:`ask` returns).
    pbest_x : ndarray (N, D); pbest_cost : ndarray (N,)
        Personal bests (``+inf`` costs before the first tell).
    best_x : ndarray (D,) or None; best_cost : float
        Global best (``None`` / ``+inf`` before the first tell).
    """

    def __init__(
        self,
        bounds: ArrayLike,
        *,
        n_particles: int = 150,
        w0: float = 1.0,
        inertia_decay: float = 0.99,
        c1: float = 2.0,
        c2: float = 2.0,
        vmax_divisor: float = 10.0,
        rng: int | np.random.Generator | None = None,
    ) -> None:
        self._bounds = check_bounds(bounds)
        self.n_particles = check_int(n_particles, "n_particles", 2, MAX_PARTICLES)
        check_swarm_size(self.n_particles, self.dims)
        self.w0 = check_real(w0, "w0", low=0.0)
        self.inertia_decay = check_real(
            inertia_decay, "inertia_decay", low=0.0, high=1.0, low_open=True
        )
        self.c1 = check_real(c1, "c1", low=0.0)
        self.c2 = check_real(c2, "c2", low=0.0)
        self.vmax_divisor = check_real(vmax_divisor, "vmax_divisor", low=0.0, low_open=True)
        self._rng = make_rng(rng)

        n, d = self.n_particles, self.dims
        lb, ub = self.lb, self.ub
        # Clip: lb + (ub - lb) * u can round one ulp past ub.
        self.positions: FloatArray = np.clip(lb + (ub - lb) * self._rng.random((n, d)), lb, ub)
        self.velocities: FloatArray = self.vmax * (2.0 * self._rng.random((n, d)) - 1.0)
        self.pbest_x: FloatArray = self.positions.copy()
        self.pbest_cost: FloatArray = np.full(n, np.inf)
        self.best_x: FloatArray | None = None
        self.best_cost: float = math.inf
        self.iteration: int = 0

    # ------------------------------------------------------------------ geometry
    @property
    def bounds(self) -> FloatArray:
        """``(D, 2)`` box bounds (a copy)."""
        return self._bounds.copy()

    @property
    def lb(self) -> FloatArray:
        """``(D,)`` lower bounds."""
        return self._bounds[:, 0]

    @property
    def ub(self) -> FloatArray:
        """``(D,)`` upper bounds."""
        return self._bounds[:, 1]

    @property
    def dims(self) -> int:
        """Number of dimensions ``D``."""
        return int(self._bounds.shape[0])

    @property
    def vmax(self) -> FloatArray:
        """``(D,)`` velocity limit ``(ub - lb) / vmax_divisor``."""
        return (self.ub - self.lb) / self.vmax_divisor

    @property
    def inertia(self) -> float:
        """Inertia weight the next velocity update uses, ``w0 * inertia_decay**iteration``."""
        # Computed from the iteration count (not multiplied up) so a restored swarm
        # gets the very same float.
        return self.w0 * self.inertia_decay**self.iteration

    @property
    def rng(self) -> np.random.Generator:
        """The swarm's random generator."""
        return self._rng

    # ------------------------------------------------------------------ ask/tell
    def ask(self) -> FloatArray:
        """Return a copy of the ``(N, D)`` positions whose costs the next :meth:`tell` expects."""
        return self.positions.copy()

    def tell(self, costs: ArrayLike) -> None:
        """Record the costs of the positions from :meth:`ask`, then move the swarm.

        ``costs`` has shape ``(N,)`` and must be finite. A personal best is replaced only
        on strict improvement; the global best is the lowest-index minimum of the personal
        bests and is replaced only when strictly better than the current one.
        """
        c = real_array(costs, "costs")
        if c.shape != (self.n_particles,):
            raise ShapeError(f"costs must have shape ({self.n_particles},), got {c.shape}", "costs")
        if not np.all(np.isfinite(c)):
            bad = int(np.flatnonzero(~np.isfinite(c))[0])
            raise NonFiniteError(f"costs must be finite; costs[{bad}] = {c[bad]!r}", "costs")

        improved = c < self.pbest_cost
        self.pbest_cost[improved] = c[improved]
        self.pbest_x[improved] = self.positions[improved]
        k = int(np.argmin(self.pbest_cost))  # argmin returns the lowest index on ties
        if self.pbest_cost[k] < self.best_cost:
            self.best_cost = float(self.pbest_cost[k])
            self.best_x = self.pbest_x[k].copy()
        self._move()
        self.iteration += 1

    def _move(self) -> None:
        n, d = self.n_particles, self.dims
        assert self.best_x is not None
        r1 = self._rng.random((n, d))
        r2 = self._rng.random((n, d))
        x, v = self.positions, self.velocities
        vmax = self.vmax
        v = (
            self.inertia * v
            + self.c1 * r1 * (self.pbest_x - x)
            + self.c2 * r2 * (self.best_x[None, :] - x)
        )
        v = np.clip(v, -vmax, vmax)
        x = x + v
        # Clamp to the box and stop the offending component so it does not keep
        # pushing against the wall in the next generation.
        outside = (x < self.lb) | (x > self.ub)
        x = np.clip(x, self.lb, self.ub)
        v[outside] = 0.0
        self.positions, self.velocities = x, v

    # ------------------------------------------------------------------ state
    @property
    def state(self) -> dict[str, Any]:
        """A JSON-serialisable snapshot; :meth:`from_state` continues it bit-identically.

        Floats are plain Python floats (``json`` writes ``repr``, exact for float64);
        non-finite costs (before the first tell) are stored as ``None``.
        """
        return {
            "version": STATE_VERSION,
            "bounds": self._bounds.tolist(),
            "n_particles": self.n_particles,
            "w0": self.w0,
            "inertia_decay": self.inertia_decay,
            "c1": self.c1,
            "c2": self.c2,
            "vmax_divisor": self.vmax_divisor,
            "iteration": self.iteration,
            "positions": self.positions.tolist(),
            "velocities": self.velocities.tolist(),
            "pbest_x": self.pbest_x.tolist(),
            "pbest_cost": _floats_or_none(self.pbest_cost),
            "best_x": None if self.best_x is None else self.best_x.tolist(),
            "best_cost": self.best_cost if math.isfinite(self.best_cost) else None,
            "rng": to_jsonable(self._rng.bit_generator.state, tagged=True),
        }

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> ParticleSwarm:
        """Rebuild a swarm from :attr:`state` (possibly after a JSON round trip).

        Raises :class:`~fuzzy_l1.errors.ConfigError` (field ``"state"``) when the dict is
        malformed or from another layout version.
        """
        try:
            if state.get("version") != STATE_VERSION:
                raise ConfigError(
                    f"swarm state version {state.get('version')!r} != {STATE_VERSION}",
                    "state",
                )
            swarm = cls(
                state["bounds"],
                n_particles=state["n_particles"],
                w0=state["w0"],
                inertia_decay=state["inertia_decay"],
                c1=state["c1"],
                c2=state["c2"],
                vmax_divisor=state["vmax_divisor"],
                rng=0,  # any seed: the bit-generator state is replaced below
            )
            n, d = swarm.n_particles, swarm.dims

            def arr(key: str, shape: tuple[int, ...]) -> FloatArray:
                raw = state[key]
                if key == "pbest_cost" and isinstance(raw, list):
                    raw = [np.inf if v is None else v for v in raw]
                a = np.array(real_array(raw, f"state.{key}"), dtype=np.float64)
                if a.shape != shape:
                    raise ShapeError(
                        f"state[{key!r}] has shape {a.shape}, expected {shape}", "state"
                    )
                return a

            swarm.positions = arr("positions", (n, d))
            swarm.velocities = arr("velocities", (n, d))
            swarm.pbest_x = arr("pbest_x", (n, d))
            swarm.pbest_cost = arr("pbest_cost", (n,))
            swarm.best_x = None if state["best_x"] is None else arr("best_x", (d,))
            best = state["best_cost"]
            swarm.best_cost = math.inf if best is None else check_real(best, "state.best_cost")
            swarm.iteration = check_int(state["iteration"], "state.iteration", 0)
            if (swarm.best_x is None) != (swarm.iteration == 0):
                raise ConfigError("state: best_x must be set exactly when iteration > 0", "state")
            swarm._check_restored()
            rs = from_tagged(state["rng"])
            if rs.get("bit_generator") not in _BIT_GENERATORS:
                raise ConfigError(
                    f"state.rng: unknown bit generator {rs.get('bit_generator')!r}", "state"
                )
            bit_gen = getattr(np.random, rs["bit_generator"])()
            bit_gen.state = rs
            swarm._rng = np.random.Generator(bit_gen)
        except ConfigError:
            raise
        except (KeyError, TypeError, ValueError, AttributeError, OverflowError) as exc:
            raise ConfigError(f"malformed swarm state: {exc!r}", "state") from exc
        return swarm

    def _check_restored(self) -> None:
        """A restored state must be one the swarm can reach: positions and bests inside
        the box, finite velocities within ``vmax``, the global best the best of the
        personal bests."""
        lb, ub, vmax = self.lb, self.ub, self.vmax
        for key in ("positions", "pbest_x"):
            a = getattr(self, key)
            if not (np.all(np.isfinite(a)) and np.all(a >= lb) and np.all(a <= ub)):
                raise ConfigError(f"state.{key}: not finite and inside the bounds", "state")
        v = self.velocities
        if not (np.all(np.isfinite(v)) and np.all(np.abs(v) <= vmax)):
            raise ConfigError("state.velocities: not finite and within vmax", "state")
        c = self.pbest_cost
        if np.any(np.isnan(c)) or np.any(c == -np.inf):
            raise ConfigError("state.pbest_cost: NaN or -inf", "state")
        if self.best_x is None:
            if np.any(np.isfinite(c)) or math.isfinite(self.best_cost):
                raise ConfigError("state: costs recorded before the first tell", "state")
            return
        bx = self.best_x
        if not (np.all(np.isfinite(bx)) and np.all(bx >= lb) and np.all(bx <= ub)):
            raise ConfigError("state.best_x: not finite and inside the bounds", "state")
        if not np.all(np.isfinite(c)) or self.best_cost != float(np.min(c)):
            raise ConfigError("state.best_cost: not the least of the personal bests", "state")

    def __repr__(self) -> str:
        return (
            f"ParticleSwarm(dims={self.dims}, n_particles={self.n_particles}, "
            f"iteration={self.iteration}, best_cost={self.best_cost:.6g})"
        )
