"""Plants, filters and unmodeled blocks read from python-control systems: the same plant as
its scenario file, simulated bit for bit; a transfer function's realisation against
python-control's own step response and the documented state names; every bad system a
typed error naming its field."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.signal import StateSpace as ScipyStateSpace
from scipy.signal import TransferFunction as ScipyTransferFunction

import fuzzy_l1
from fuzzy_l1 import ConfigError, DesignError, NonFiniteError, ShapeError

control = pytest.importorskip("control")

DOUBLE_INTEGRATOR = ([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]])


def _same_run(a, b):
    """Bit-identical simulations: every recorded array and the cost."""
    assert a.cost == b.cost
    for name in ("t", "y", "u", "u_ad", "k", "x", "x_hat", "omega_hat", "theta_hat"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


@pytest.fixture(scope="module")
def case2():
    # The shipped file, shortened: the plant, the unmodeled block and the filter all matter.
    return dataclasses.replace(fuzzy_l1.Scenario.from_toml(fuzzy_l1.paper_case_path(2)), t_end=1.0)


def _from_control(file_scenario, plant_sys):
    p = file_scenario.plant
    plant = fuzzy_l1.Plant.from_control(
        plant_sys,
        poles=p.poles,
        input_channel=fuzzy_l1.InputChannel(kind="lag", omega_a=75.0),
        unmodeled=fuzzy_l1.Unmodeled.from_control(control.tf([1, -1], [1, 3, 2])),
        nonlinearity="paper2",
    )
    l1 = fuzzy_l1.L1Settings.from_control(control.tf([1], [1, 0]))
    return dataclasses.replace(file_scenario, plant=plant, l1=l1)


@pytest.mark.parametrize(
    "plant_sys",
    [control.ss(*DOUBLE_INTEGRATOR), control.tf([1], [1, 0, 0])],
    ids=["StateSpace", "TransferFunction 1/s^2"],
)
def test_python_control_plant_simulates_bit_identically_to_the_file(case2, plant_sys):
    sc = _from_control(case2, plant_sys)
    assert sc == case2  # the same plant, block and filter, field for field
    for gain in (None, fuzzy_l1.PAPER_REFERENCE_PARAMS):
        _same_run(fuzzy_l1.simulate(sc, gain), fuzzy_l1.simulate(case2, gain))


def test_scipy_systems_read_the_same():
    a = fuzzy_l1.Plant.from_control(ScipyStateSpace(*DOUBLE_INTEGRATOR), km=[1.0, 2.0])
    b = fuzzy_l1.Plant.from_control(ScipyTransferFunction([1.0], [1.0, 0.0, 0.0]), km=[1.0, 2.0])
    c = fuzzy_l1.Plant.from_control(control.tf([1], [1, 0, 0]), km=[1.0, 2.0])
    assert a == b == c


def _step_states(A, b, t):
    """States of ``ẋ = A x + b``, ``x(0) = 0``, at ``t``, exactly: the block exponential
    ``expm([[A, b], [0, 0]] t)`` holds ``∫₀ᵗ e^{As} b ds`` (scipy only)."""
    n = len(b)
    m = np.zeros((n + 1, n + 1))
    m[:n, :n], m[:n, n] = A, b
    return np.array([expm(m * ti)[:n, n] for ti in t])


# A stable third-order plant with a zero, and an unstable one with a non-monic
# denominator and leading zeros in the numerator.
PLANTS = [
    ([1.0, 3.0], [1.0, 4.0, 6.0, 4.0]),
    ([0.0, 0.0, 2.0, -1.0], [2.0, 1.0, -3.0, 0.5]),
]


@pytest.mark.parametrize("num, den", PLANTS)
def test_transfer_function_plant_matches_python_control_step_response(num, den):
    plant = fuzzy_l1.Plant.from_control(control.tf(num, den), km=[0.0, 0.0, 0.0])
    A, b, c = np.array(plant.A), np.array(plant.b), np.array(plant.c)
    t = np.linspace(0.0, 3.0, 61)
    x = _step_states(A, b, t)
    ref = control.step_response(control.tf(num, den), T=t)
    assert np.allclose(x @ c, ref.outputs, rtol=1e-9, atol=1e-10)
    # The documented state names: D(s) w = u, x1 = w, x2 = dw/dt, x3 = d²w/dt².
    for i, numerator in enumerate(([1.0], [1.0, 0.0], [1.0, 0.0, 0.0])):
        w = control.step_response(control.tf(numerator, np.asarray(den) / den[0]), T=t)
        assert np.allclose(x[:, i], w.outputs, rtol=1e-9, atol=1e-10), f"x{i + 1}"


def test_double_integrator_realisation_is_the_paper_plant():
    plant = fuzzy_l1.Plant.from_control(control.tf([1], [1, 0, 0]), km=[1.0, 1.0])
    assert plant.A == ((0.0, 1.0), (0.0, 0.0)) and plant.b == (0.0, 1.0)
    assert plant.c == (1.0, 0.0)
    # +0.0 everywhere, as a file holds it (not the -0.0 of a negated zero coefficient)
    assert all(np.signbit(v) == False for row in plant.A for v in row)  # noqa: E712


def test_filter_and_block_from_transfer_functions():
    l1 = fuzzy_l1.L1Settings.from_control(control.tf([3.0], [1.0, 2.0]), gamma=1e5)
    assert (l1.filter_num, l1.filter_den, l1.gamma) == ((3.0,), (1.0, 2.0), 1e5)
    z = fuzzy_l1.Unmodeled.from_control(control.tf([0, 1, -1], [1, 3, 2]), drive="x1")
    assert (z.num, z.den, z.drive) == ((1.0, -1.0), (1.0, 3.0, 2.0), "x1")


def _raises(exc, field, fn, *args, **kwargs):
    with pytest.raises(exc) as info:
        fn(*args, **kwargs)
    assert isinstance(info.value, fuzzy_l1.FuzzyL1Error)
    assert info.value.field == field, info.value.field
    return str(info.value)


def test_bad_plants_are_typed_errors_naming_the_field():
    from_control = fuzzy_l1.Plant.from_control
    two_inputs = control.ss([[0.0]], [[1.0, 1.0]], [[1.0]], [[0.0, 0.0]])
    _raises(ShapeError, "plant.sys.B", from_control, two_inputs, km=[1.0])
    feedthrough = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.5]])
    assert "D = 0.5" in _raises(ConfigError, "plant.sys.D", from_control, feedthrough, km=[1.0])
    discrete = control.ss([[0.5]], [[1.0]], [[1.0]], [[0.0]], 0.1)
    _raises(ConfigError, "plant.sys.dt", from_control, discrete, km=[1.0])
    _raises(ConfigError, "plant.sys.num", from_control, control.tf([1, 1], [1, 2]), km=[1.0])
    _raises(ConfigError, "plant.sys.den", from_control, control.tf([1], [1]), km=[1.0])
    _raises(ShapeError, "plant.sys", from_control, control.tf([[[1]], [[1]]], [[[1, 1]], [[1, 2]]]), km=[1.0])  # fmt: skip
    _raises(ConfigError, "plant.sys", from_control, [[0.0, 1.0]], km=[1.0])
    nan = control.ss([[np.nan]], [[1.0]], [[1.0]], [[0.0]])
    _raises(NonFiniteError, "plant.sys.A", from_control, nan, km=[1.0])
    _raises(ConfigError, "plant.A", from_control, control.tf(1, [1, 0]), km=[1.0], A=[[1.0]])
    _raises(ConfigError, "plant.poles", from_control, control.tf(1, [1, 0]))  # neither
    # Validated as every plant is: an uncontrollable pair is refused when designed.
    uncontrollable = control.ss([[-1.0, 0.0], [0.0, -2.0]], [[1.0], [0.0]], [[1.0, 1.0]], 0)
    plant = from_control(uncontrollable, poles=[-3.0, -4.0], nonlinearity="zero")
    assert "controllable" in _raises(DesignError, "plant", fuzzy_l1.Scenario, plant=plant)


def test_bad_filters_and_blocks_are_typed_errors():
    ss = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])
    assert "ss2tf" in _raises(ConfigError, "plant.unmodeled", fuzzy_l1.Unmodeled.from_control, ss)
    _raises(ConfigError, "l1.filter", fuzzy_l1.L1Settings.from_control, ss)
    _raises(ConfigError, "l1.filter_num", fuzzy_l1.L1Settings.from_control, control.tf(1, [1, 0]), filter_num=[1.0])  # fmt: skip
    biproper = fuzzy_l1.L1Settings.from_control(control.tf([1, 1], [1, 2]))
    with pytest.raises(fuzzy_l1.FuzzyL1Error) as info:
        fuzzy_l1.Scenario(l1=biproper)
    assert info.value.field == "l1.filter.num"


def test_reading_needs_no_python_control_and_writing_names_the_extra():
    # A fresh interpreter where `import control` fails: systems are read by duck typing.
    code = """
import sys
sys.modules["control"] = None
import fuzzy_l1
from scipy.signal import TransferFunction
plant = fuzzy_l1.Plant.from_control(TransferFunction([1.0], [1.0, 0.0, 0.0]), km=[4.0, 4.0])
assert plant.A == ((0.0, 1.0), (0.0, 0.0))
try:
    fuzzy_l1.Scenario(plant=plant).linearised(20.0)
except ImportError as exc:
    assert "fuzzy_l1[control]" in str(exc), exc
else:
    raise AssertionError("linearised without python-control")
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
