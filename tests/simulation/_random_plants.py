"""Random accepted scenarios of every shape the validator takes, for the default path.

Plant order 2–8 in companion form, ``Am`` poles drawn in [−40, −3] (real, or complex
pairs with imaginary parts up to 3), lag (20–200 rad/s), gain and identity input channels,
Γ ∈ {1e4, 1e5, 1e6}, polynomial and trigonometric nonlinearities (expressions), filters
``c/s``, ``c/(s + a)`` and a second-order low-pass, with or without an unmodeled block,
references with and without a jump after the start. Used by
tests/simulation/test_default_path.py (a seeded subset) and
benches/default_path_coverage.py (hundreds of draws).
"""

from __future__ import annotations

import numpy as np

import fuzzy_l1 as f

SEED = 20261220


def _poles(rng: np.random.Generator, n: int) -> tuple[complex, ...]:
    poles: list[complex] = []
    while len(poles) < n:
        re = float(rng.uniform(-40.0, -3.0))
        if n - len(poles) >= 2 and rng.random() < 0.5:
            im = float(rng.uniform(0.1, 3.0))
            poles += [complex(re, im), complex(re, -im)]
        else:
            poles.append(complex(re, 0.0))
    return tuple(poles)


def _nonlinearity(rng: np.random.Generator, n: int) -> str:
    i, j = (int(v) for v in rng.integers(1, n + 1, 2))
    a, b = (float(round(v, 3)) for v in rng.uniform(0.1, 1.0, 2))
    return str(
        rng.choice(
            [
                f"{a}*x{i}^2 - {b}*x{j}^3",
                f"{a}*x{i}*x{j} + {b}*x{n}^2",
                f"{a}*sin(x{i}) + {b}*cos(x{j})*x{i}",
                f"{a}*sin(2*t) + {b}*x{j}*cos(x{i})",
                "0",
            ]
        )
    )


def _filter(rng: np.random.Generator) -> tuple[tuple[float, ...], tuple[float, ...]]:
    kind = int(rng.integers(0, 3))
    if kind == 0:
        return (float(rng.uniform(0.5, 2.0)),), (1.0, 0.0)
    if kind == 1:
        a = float(rng.uniform(0.5, 10.0))
        return (a * float(rng.uniform(0.5, 2.0)),), (1.0, a)
    w = float(rng.uniform(20.0, 80.0))
    return (w * w,), (1.0, 1.4 * w, w * w)


def _reference(rng: np.random.Generator, t_end: float) -> f.Reference:
    amp, om = float(rng.uniform(0.5, 1.5)), float(rng.uniform(0.3, 2.0))
    kind = int(rng.integers(0, 4))
    if kind == 0:
        return f.Reference(kind="cosine", amplitude=amp, omega=om)
    if kind == 1:
        return f.Reference(kind="sine", amplitude=amp, omega=om, offset=0.2)
    if kind == 2:
        return f.Reference(kind="step", value=amp)
    start = float(np.round(rng.uniform(0.2, 0.6) * t_end, 2))
    return f.Reference(
        kind="sum",
        terms=(
            f.Reference(kind="cosine", amplitude=amp / 2, omega=om),
            f.Reference(kind="step", value=0.5, start=start),
        ),
    )


def random_plant_scenario(rng: np.random.Generator, i: int, t_end: float = 2.0) -> f.Scenario:
    """One seeded draw (see the module docstring); the default integrator, ``dt`` 1e-5 s."""
    n = int(rng.integers(2, 9))
    a = np.zeros((n, n))
    a[:-1, 1:] = np.eye(n - 1)
    a[-1, :] = rng.uniform(-2, 2, n)
    b, c = np.eye(n)[-1], np.eye(n)[0]
    chan_kind = str(rng.choice(["lag", "gain", "identity"]))
    chan = f.InputChannel(
        kind=chan_kind, omega_a=float(rng.uniform(20, 200)), gain=float(rng.uniform(0.5, 1.5))
    )
    nonlinearity = _nonlinearity(rng, n)
    unmodeled = None
    if rng.random() < 0.3:
        unmodeled = f.Unmodeled(drive="linear", drive_weights=tuple(rng.uniform(-1, 1, n)))
        nonlinearity += " + 0.5*z"
    num, den = _filter(rng)
    gamma = float(rng.choice([1e4, 1e5, 1e6]))
    plant = f.Plant(
        A=a,
        b=b,
        c=c,
        poles=_poles(rng, n),
        input_channel=chan,
        unmodeled=unmodeled,
        nonlinearity=nonlinearity,
    )
    return f.Scenario(
        name=f"plant {i}: n={n} {chan_kind} gamma={gamma:.0e} D={num}/{den} nl={nonlinearity}",
        plant=plant,
        l1=f.L1Settings(gamma=gamma, filter_num=num, filter_den=den),
        schedule=f.GainScheduleSettings(k_fixed=float(rng.uniform(10, 30))),
        reference=_reference(rng, t_end),
        t_end=t_end,
        dt=1e-5,
    )
