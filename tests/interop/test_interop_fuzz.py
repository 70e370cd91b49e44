"""The .fis and .fll readers on arbitrary text: they either return a description the
core compiles, or raise FuzzyFileError (with the file and a key); nothing else escapes.
Bounded: a fixed number of examples, each on a small input."""

from __future__ import annotations

import string

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_interop_errors import FIS, FLL

from fuzzy_l1 import FuzzyFileError, FuzzyGain
from fuzzy_l1._interop import loads_fis, loads_fll

SETTINGS = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
ALPHABET = string.printable + "ßé€\x00"


def _must_be_clean(loads, text: str) -> None:
    try:
        desc = loads(text, "fuzz.txt")
    except FuzzyFileError as exc:
        assert exc.path == "fuzz.txt"
        assert exc.field
        return
    # Accepted: it must also compile, or fail with a typed error naming a field.
    try:
        for name in [o["name"] for o in desc["outputs"]]:
            FuzzyGain.from_description(desc, output=name)
    except ValueError as exc:
        assert getattr(exc, "field", None)


@st.composite
def mutated(draw, base: str):
    """The base file with a few random cuts, insertions and line swaps."""
    lines = base.splitlines()
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["cut", "insert", "swap", "truncate", "replace"]))
        i = draw(st.integers(0, len(lines) - 1))
        if op == "cut" and len(lines) > 1:
            del lines[i]
        elif op == "insert":
            lines.insert(i, draw(st.text(ALPHABET, max_size=40)))
        elif op == "swap":
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif op == "truncate":
            lines[i] = lines[i][: draw(st.integers(0, len(lines[i])))]
        else:
            k = draw(st.integers(0, max(len(lines[i]) - 1, 0)))
            lines[i] = lines[i][:k] + draw(st.text(ALPHABET, max_size=3)) + lines[i][k + 1 :]
    return "\n".join(lines) + "\n"


@SETTINGS
@given(mutated(FIS))
def test_fis_reader_on_mutated_files(text):
    _must_be_clean(loads_fis, text)


@SETTINGS
@given(mutated(FLL))
def test_fll_reader_on_mutated_files(text):
    _must_be_clean(loads_fll, text)


@settings(max_examples=200, deadline=None)
@given(st.text(ALPHABET, max_size=300))
def test_readers_on_arbitrary_text(text):
    _must_be_clean(loads_fis, text)
    _must_be_clean(loads_fll, text)
