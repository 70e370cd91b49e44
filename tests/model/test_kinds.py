"""The one list of section kinds: the core's ``KINDS``. Each kind listed is accepted by
the core's conversion, an unknown one is refused naming the field, and the package's
per-kind tables (file keys, term parameter counts) cover exactly the listed kinds."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import fuzzy_l1 as f
from fuzzy_l1 import _core
from fuzzy_l1 import errors as E
from fuzzy_l1._io.scenario_file import CHANNEL_FIELDS, INTEGRATOR_FIELDS
from fuzzy_l1._model.fuzzy_gain import _PARAMS
from fuzzy_l1._model.reference import REFERENCE_FIELDS

BASE = f.paper_scenario(2, t_end=0.05)  # has the unmodeled block paper2 reads


def _with(section: str, value: dict) -> dict:
    spec = BASE.to_core()
    if section in ("nonlinearity", "input_channel"):
        spec["plant"][section] = value
    elif section == "drive":
        spec["plant"]["unmodeled"] = {"num": [1.0, -1.0], "den": [1.0, 3.0, 2.0], "drive": value}
    else:
        spec[section] = value
    return spec


SAMPLES = {
    "nonlinearity": {"weights": [0.0, 0.0], "expr": "x1"},
    "drive": {"weights": [1.0, 0.0], "expr": "x1"},
    "input_channel": {"omega_a": 75.0, "gain": 1.0},
    "integrator": dataclasses.asdict(f.Integrator(kind="multirate")),
}


@pytest.mark.parametrize("section", sorted(SAMPLES))
def test_every_listed_kind_is_accepted_and_no_other(section):
    for kind in _core.KINDS[section]:
        _core.Model(_with(section, {**SAMPLES[section], "kind": kind}))
    with pytest.raises(E.FuzzyL1Error) as info:
        _core.Model(_with(section, {**SAMPLES[section], "kind": "bogus"}))
    assert "kind" in str(info.value.field)


def test_reference_kinds_are_the_cores():
    assert tuple(REFERENCE_FIELDS) == tuple(_core.KINDS["reference"])
    for kind in _core.KINDS["reference"]:
        ref = f.Reference(kind=kind, expr="sin(t)", times=(0.0, 1.0), values=(0.0, 1.0),
                          terms=(f.Reference(),))  # fmt: skip
        ref.evaluate([0.0, 0.5])
    for interpolation in _core.KINDS["interpolation"]:
        f.Reference(kind="sampled", times=(0.0, 1.0), values=(0.0, 1.0),
                    interpolation=interpolation).evaluate([0.5])  # fmt: skip
    with pytest.raises(E.FuzzyL1Error):
        _core.reference_eval({**f.Reference().to_core(), "kind": "bogus"}, np.zeros(1))


def test_file_tables_and_term_kinds_cover_the_cores():
    assert tuple(CHANNEL_FIELDS) == tuple(_core.KINDS["input_channel"])
    assert tuple(INTEGRATOR_FIELDS) == tuple(_core.KINDS["integrator"])
    assert tuple(_PARAMS) == tuple(_core.KINDS["term"])
    valid = {
        "gaussian": [0.5, 0.2],
        "gauss2mf": [0.1, 0.3, 0.1, 0.7],
        "gbellmf": [0.2, 2.0, 0.5],
        "sigmf": [10.0, 0.5],
        "dsigmf": [10.0, 0.3, 10.0, 0.7],
        "psigmf": [10.0, 0.3, -10.0, 0.7],
        "smf": [0.2, 0.8],
        "zmf": [0.2, 0.8],
        "pimf": [0.0, 0.3, 0.7, 1.0],
        "constant": [0.5],
    }
    for kind, n in _PARAMS.items():
        params = valid.get(kind, [0.0, 0.5, 1.0, 1.0][:n])
        var = f.FuzzyVariable("e", (0.0, 1.0), (f.Term("A", kind, params),))
        _core.FuzzySystem([var.to_core()], var.to_core(), [([0], 0, 1.0)])
