#!/usr/bin/env bash
# Build the abi3 wheel and the sdist, then install each the way a user would:
# the wheel into a fresh venv with no Rust toolchain on PATH, the sdist through pip.
set -euo pipefail
cd "$(dirname "$0")/.."
out=build/wheels
rm -rf "$out" build/venv-wheel build/venv-sdist
maturin build --release --out "$out" -q
maturin sdist --out "$out"
wheel=$(ls "$out"/fuzzy_l1-*-cp311-abi3-*.whl)
sdist=$(ls "$out"/fuzzy_l1-*.tar.gz)
echo "built $wheel and $sdist"

# PATH without any directory that holds cargo or rustc.
nocargo=$(printf '%s' "$PATH" | tr ':' '\n' |
  while read -r d; do [ -x "$d/cargo" ] || [ -x "$d/rustc" ] || printf '%s:' "$d"; done)
python3 -m venv build/venv-wheel
env PATH="$PWD/build/venv-wheel/bin:${nocargo%:}" CARGO_HOME=/nonexistent RUSTUP_HOME=/nonexistent \
  bash -c '
    set -euo pipefail
    ! command -v cargo >/dev/null || { echo "cargo still on PATH"; exit 1; }
    pip install --quiet "$1"
    cd build   # import the installed package, not the source tree
    fuzzy-l1 --version
    python - <<PY
import dataclasses, fuzzy_l1 as fl
sc = dataclasses.replace(fl.paper_scenario(1), t_end=0.5)
res = fl.optimize(sc, n_particles=4, iters=2, rng=0, progress=False)
assert res.success and res.nfev == 8, res
print("wheel smoke test: optimize ok, J =", res.fun, "version", fl.__version__)
PY
  ' _ "$wheel"

python3 -m venv build/venv-sdist
build/venv-sdist/bin/pip install --quiet "$sdist"
(cd build && venv-sdist/bin/fuzzy-l1 --version)
echo "sdist installs and runs"
