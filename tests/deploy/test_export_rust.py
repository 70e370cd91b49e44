"""The exported Rust crate: the vendored controller crate is the repository's
``deploy/`` byte for byte, and ``cargo test`` in the export replays the recorded vectors
bit for bit (and fails when one of them is changed)."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from _exports import STEPS, write
from _toolchain import need

from fuzzy_l1._native import _core

ROOT = Path(__file__).resolve().parents[2]


def test_the_vendored_sources_are_the_deploy_crate_itself():
    crate = ROOT / "deploy"
    on_disk = {"Cargo.toml"} | {f"src/{p.name}" for p in (crate / "src").glob("*.rs")}
    embedded = dict(_core.deploy_sources())
    assert set(embedded) == on_disk
    for rel, text in embedded.items():
        assert (crate / rel).read_text(encoding="utf-8") == text, rel


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    return tmp_path_factory.mktemp("rust_exports")


@pytest.fixture(params=["f32", "f64"])
def crate(request, root):
    return write(root, 3, "fuzzy", request.param, lang="rust")


def _cargo_test(folder: Path) -> subprocess.CompletedProcess[str]:
    cargo = need("cargo")
    env = {**os.environ, "CARGO_TARGET_DIR": str(folder / "target"), "CARGO_NET_OFFLINE": "1"}
    cmd = [cargo, "test", "--offline", "-q", "--test", "vectors"]
    return subprocess.run(cmd, cwd=folder, capture_output=True, text=True, timeout=600, env=env)


def test_cargo_test_replays_the_vectors(crate):
    assert (crate / "fuzzy-l1-deploy" / "src" / "lib.rs").is_file()
    size = (crate / "tests" / "vectors.bin").stat().st_size
    assert size in (STEPS * 12 * 4, STEPS * 12 * 8)  # x (2), r, ṙ; u, k, u_ad, σ̂ (2), ξ, x̂ (2)
    proc = _cargo_test(crate)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "1 passed" in proc.stdout


def test_cargo_test_fails_on_a_changed_vector(root, tmp_path):
    crate = write(root, 3, "fuzzy", "f32", lang="rust")
    bad = tmp_path / "bad"
    shutil.copytree(crate, bad, ignore=shutil.ignore_patterns("target"))
    data = bytearray((bad / "tests" / "vectors.bin").read_bytes())
    at = 4 * (4 + 1)  # step 0, output 1: k
    k = np.frombuffer(bytes(data[at : at + 4]), dtype="<f4")[0]
    data[at : at + 4] = np.nextafter(k, np.float32(np.inf)).astype("<f4").tobytes()
    (bad / "tests" / "vectors.bin").write_bytes(bytes(data))
    proc = _cargo_test(bad)
    assert proc.returncode != 0
    assert "step 0, output 1" in proc.stderr + proc.stdout
