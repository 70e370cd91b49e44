"""Checkpoints whose checksum is right but whose content is not a state this run can
continue: every one is a CheckpointError that leaves the file untouched."""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from _objectives import sphere

from fuzzy_l1._tune.checkpoint import checksum, load_checkpoint, save_checkpoint
from fuzzy_l1._tune.optimize import optimize
from fuzzy_l1.errors import CheckpointError

RUN: dict[str, Any] = {
    "objective": sphere,
    "bounds": [[-1.0, 1.0]] * 3,
    "n_particles": 4,
    "rng": 2,
    "progress": False,
}

Edit = Callable[[dict[str, Any], dict[str, Any]], None]


def _set(section: str, key: str, value: Any) -> Edit:
    def edit(fp: dict[str, Any], pl: dict[str, Any]) -> None:
        target = fp if section == "fingerprint" else pl["swarm"] if section == "swarm" else pl
        target[key] = value

    return edit


def _del(key: str) -> Edit:
    return lambda fp, pl: fp.pop(key)


def _cell(key: str, value: Any) -> Edit:
    def edit(fp: dict[str, Any], pl: dict[str, Any]) -> None:
        pl["swarm"][key][0][0] = value

    return edit


EDITS: dict[str, Edit] = {
    "fingerprint key null": _set("fingerprint", "objective", None),
    "fingerprint key missing": _del("objective"),
    "fingerprint key extra": _set("fingerprint", "extra", 1),
    "fingerprint bounds null": _set("fingerprint", "bounds", None),
    "position outside the box": _cell("positions", 5.0),
    "velocity beyond vmax": _cell("velocities", 1.0),
    "personal best outside the box": _cell("pbest_x", -7.0),
    "positions of the wrong shape": lambda fp, pl: pl["swarm"]["positions"].pop(),
    "best cost not the least": _set("swarm", "best_cost", -1.0),
    "population outside the box": lambda fp, pl: pl["population"][0].__setitem__(0, 9.0),
    "population costs short": lambda fp, pl: pl["population_costs"].pop(),
    "nfev inconsistent": _set("payload", "nfev", 3),
    "nfev a string": _set("payload", "nfev", "8"),
    "elapsed negative": _set("payload", "elapsed", -1.0),
    "history renumbered": lambda fp, pl: pl["history"][0].__setitem__("generation", 5),
    "unknown bit generator": lambda fp, pl: pl["swarm"]["rng"].__setitem__("bit_generator", "seed"),
    "iteration a bool": _set("swarm", "iteration", True),
}


@pytest.fixture(scope="module")
def sections(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, Any], dict[str, Any]]:
    ck = tmp_path_factory.mktemp("ck") / "run.ckpt"
    optimize(**RUN, iters=2, checkpoint=ck)
    return load_checkpoint(ck)


@pytest.mark.parametrize("name", sorted(EDITS))
def test_inconsistent_content_is_refused(
    sections: tuple[dict[str, Any], dict[str, Any]], tmp_path: Path, name: str
) -> None:
    fp, pl = copy.deepcopy(sections)
    EDITS[name](fp, pl)
    ck = tmp_path / "run.ckpt"
    save_checkpoint(ck, fp, pl)  # a valid checksum over the edited content
    before = ck.read_bytes()
    with pytest.raises(CheckpointError) as info:
        optimize(**RUN, iters=3, checkpoint=ck, resume=True)
    assert info.value.field == "checkpoint" and ck.read_bytes() == before


def test_nan_in_a_checkpoint_is_refused(
    sections: tuple[dict[str, Any], dict[str, Any]], tmp_path: Path
) -> None:
    fp, pl = copy.deepcopy(sections)
    sha = checksum(fp, pl)
    pl["swarm"]["velocities"][0][0] = float("nan")
    doc = {"format": "fuzzy_l1.checkpoint", "version": 2, "sha256": sha}
    text = json.dumps({**doc, "fingerprint": fp, "payload": pl}, separators=(",", ":"))
    ck = tmp_path / "run.ckpt"
    ck.write_text(text)
    with pytest.raises(CheckpointError, match="corrupt"):
        optimize(**RUN, iters=3, checkpoint=ck, resume=True)
    assert ck.read_text() == text


def test_unedited_checkpoint_resumes(
    sections: tuple[dict[str, Any], dict[str, Any]], tmp_path: Path
) -> None:
    ck = tmp_path / "run.ckpt"
    save_checkpoint(ck, *copy.deepcopy(sections))
    assert optimize(**RUN, iters=3, checkpoint=ck, resume=True).nit == 3
