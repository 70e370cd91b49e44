#!/usr/bin/env bash
# Build the documentation site into build/site with zero warnings allowed.
# Needs the package installed with the docs extra: pip install ".[docs]".
# The gallery runs the examples (quick settings), so the figures shown are current.
set -euo pipefail
cd "$(dirname "$0")/.."
python -m mkdocs build --strict --clean "$@"
