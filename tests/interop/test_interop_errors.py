"""Malformed or unsupported .fis / .fll files: each is a FuzzyFileError (also a
ValueError) naming the file, the line and the key; nothing is dropped silently."""

from __future__ import annotations

import pytest

from fuzzy_l1 import FuzzyFileError, FuzzyGain
from fuzzy_l1._interop import _describe

FIS = """\
% a comment
[System]
Name='t'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='e'
Range=[0 1]
NumMFs=2
MF1='Z':'trimf',[-1 0 1]
MF2='P':'trimf',[0 1 2]

[Input2]
Name='de'
Range=[0 1]
NumMFs=2
MF1='Z':'trimf',[-1 0 1]
MF2='P':'gaussmf',[0.3 1]

[Output1]
Name='k'
Range=[0 10]
NumMFs=2
MF1='L':'trapmf',[0 0 2 6]
MF2='H':'trimf',[4 10 10]

[Rules]
1 1, 1 (1) : 1
2 -2, 2 (0.5) : 2
"""

FLL = """\
# a comment
Engine: t
InputVariable: e
  enabled: true
  range: 0 1
  lock-range: true
  term: Z Triangle -1 0 1
  term: P Triangle 0 1 2
OutputVariable: k
  enabled: true
  range: 0 10
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 1001
  default: nan
  lock-previous: false
  term: L Trapezoid 0 0 2 6
  term: H Triangle 4 10 10
RuleBlock: rules
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if e is Z then k is L
  rule: if e is not P then k is H with 0.5
"""


def _line_of(text: str, needle: str) -> int:
    """The line holding ``needle``; the last such line for ``"last:<needle>"``."""
    last = needle.startswith("last:")
    needle = needle.removeprefix("last:")
    hits = [i for i, ln in enumerate(text.splitlines(), 1) if needle in ln]
    return hits[-1] if last else hits[0]


# (id, old, new, key, line marker: the text of the line the error must name)
FIS_CASES = [
    ("sugeno", "Type='mamdani'", "Type='sugeno'", "System.Type", "Type="),
    ("unknown-mf", "'trimf',[0 1 2]", "'foomf',[0 1 2]", "Input1.MF2", "MF2='P':'foomf'"),
    ("param-count", "'trimf',[0 1 2]", "'trimf',[0 1]", "Input1.MF2", "MF2='P':'trimf',[0 1]"),
    ("nan-param", "[0.3 1]", "[NaN 1]", "Input2.MF2", "MF2='P':'gaussmf'"),
    ("inf-range", "Range=[0 10]", "Range=[0 Inf]", "Output1.Range", "Range=[0 Inf]"),
    ("bad-order", "[4 10 10]", "[10 4 10]", "Output1.MF2", "MF2='H'"),
    ("sigma-zero", "[0.3 1]", "[0 1]", "Input2.MF2", "MF2='P':'gaussmf'"),
    ("and-method", "AndMethod='min'", "AndMethod='einstein_product'", "System.AndMethod", "And"),
    ("or-method", "OrMethod='max'", "OrMethod='drastic_sum'", "System.OrMethod", "OrMethod"),
    ("imp-method", "ImpMethod='min'", "ImpMethod='max'", "System.ImpMethod", "ImpMethod"),
    ("agg-method", "AggMethod='max'", "AggMethod='min'", "System.AggMethod", "AggMethod"),
    ("defuzz", "DefuzzMethod='centroid'", "DefuzzMethod='wtaver'", "System.DefuzzMethod", "Def"),
    ("dup-section", "[Input2]", "[Input1]", "Input1", "last:[Input1]"),
    (
        "dup-key",
        "NumMFs=2\nMF1='Z':'trimf',[-1 0 1]\nMF2='P':'trimf'",
        "NumMFs=2\nNumMFs = 2\nMF1='Z':'trimf',[-1 0 1]\nMF2='P':'trimf'",
        "Input1.NumMFs",
        "NumMFs = 2",
    ),
    ("unknown-key", "Version=2.0", "Version=2.0\nColour='red'", "System.Colour", "Colour"),
    ("unknown-section", "[Rules]", "[Rulez]", "[Rulez]", "[Rulez]"),
    ("rule-missing-term", "2 -2, 2 (0.5)", "2 -3, 2 (0.5)", "Rules[2].antecedent[2]", "2 -3"),
    ("rule-out-term", "1 1, 1 (1)", "1 1, 3 (1)", "Rules[1].consequent[1]", "1 1, 3"),
    ("rule-arity", "1 1, 1 (1)", "1, 1 (1)", "Rules[1].antecedent", "1, 1 (1)"),
    ("rule-weight", "(0.5)", "(1.5)", "Rules[2].weight", "(1.5)"),
    ("rule-weight-nan", "(0.5)", "(nan)", "Rules[2].weight", "(nan)"),
    ("rule-conn", "(0.5) : 2", "(0.5) : 3", "Rules[2].connection", "(0.5) : 3"),
    ("rule-hedge", "2 -2, 2", "2 -2.2, 2", "Rules[2].antecedent[2]", "2 -2.2"),
    ("rule-syntax", "1 1, 1 (1) : 1", "1 1 1 1", "Rules[1]", "1 1 1 1"),
    ("neg-consequent", "1 1, 1 (1)", "1 1, -1 (1)", "Rules[1].consequent", "1 1, -1"),
    ("num-rules", "NumRules=2", "NumRules=3", "Rules", "2 -2, 2"),
    (
        "num-mfs",
        "NumMFs=2\nMF1='Z':'trimf',[-1 0 1]\nMF2='P':'trimf'",
        "NumMFs=3\nMF1='Z':'trimf',[-1 0 1]\nMF2='P':'trimf'",
        "Input1.MF3",
        "[Input1]",
    ),
    ("num-inputs", "NumInputs=2", "NumInputs=3", "Input3", None),
    ("range-order", "Range=[0 10]", "Range=[10 0]", "Output1.Range", "Range=[10 0]"),
    ("dup-label", "MF2='P':'gaussmf'", "MF2='Z':'gaussmf'", "Input2.MF2", "MF2='Z':'gaussmf'"),
    ("name-unquoted", "Name='k'", "Name=k", "Output1.Name", "Name=k"),
    ("huge-count", "NumRules=2", "NumRules=99999999999", "System.NumRules", "NumRules="),
    ("text-before", "% a comment\n[System]", "junk\n[System]", "junk", "junk"),
]

FLL_CASES = [
    ("term-class", "P Triangle 0 1 2", "P Cosine 0 1", "e.P", "term: P Cosine"),
    ("term-count", "P Triangle 0 1 2", "P Triangle 0 1", "e.P", "term: P Triangle 0 1"),
    ("term-height", "P Triangle 0 1 2", "P Triangle 0 1 2 0.5", "e.P", "0 1 2 0.5"),
    ("term-nan", "P Triangle 0 1 2", "P Triangle 0 nan 2", "e.P", "0 nan 2"),
    ("term-order", "H Triangle 4 10 10", "H Triangle 10 4 10", "k.H", "H Triangle 10 4"),
    (
        "aggregation",
        "Maximum\n  defuzzifier",
        "DrasticSum\n  defuzzifier",
        "k.aggregation",
        "aggregation:",
    ),
    (
        "bounded-sum",
        "Maximum\n  defuzzifier",
        "BoundedSum\n  defuzzifier",
        "k.aggregation",
        "aggregation:",
    ),
    ("defuzzifier", "Centroid 1001", "WeightedAverage", "k.defuzzifier", "defuzzifier:"),
    ("resolution", "Centroid 1001", "Centroid 1e9", "k.defuzzifier", "defuzzifier:"),
    (
        "conjunction",
        "conjunction: Minimum",
        "conjunction: EinsteinProduct",
        "RuleBlock.conjunction",
        "conjunction:",
    ),
    (
        "implication",
        "implication: Minimum",
        "implication: Maximum",
        "RuleBlock.implication",
        "implication:",
    ),
    (
        "activation",
        "activation: General",
        "activation: Highest 2",
        "RuleBlock.activation",
        "activation:",
    ),
    ("dup-variable", "OutputVariable: k", "InputVariable: e", "e", "last:InputVariable: e"),
    ("dup-key", "  range: 0 10", "  range: 0 10\n  range: 0 10", "k.range", None),
    (
        "unknown-key",
        "  lock-previous: false",
        "  lock-previous: false\n  colour: red",
        "k.colour",
        "colour",
    ),
    ("unknown-block", "RuleBlock: rules", "RuleBook: rules", "RuleBook", "RuleBook"),
    ("rule-term", "if e is Z then", "if e is Q then", "RuleBlock.rule[1].if", "e is Q"),
    ("rule-var", "if e is Z then", "if x is Z then", "RuleBlock.rule[1].if", "x is Z"),
    (
        "rule-mixed",
        "if e is Z then k is L",
        "if e is Z and e is P or e is Z then k is L",
        "RuleBlock.rule[1].if",
        "or e is Z",
    ),
    ("rule-hedge", "if e is Z then", "if e is very Z then", "RuleBlock.rule[1].if", "very"),
    ("rule-weight", "with 0.5", "with 2", "RuleBlock.rule[2].with", "with 2"),
    ("rule-then", "if e is Z then k is L", "if e is Z k is L", "RuleBlock.rule[1]", "e is Z k"),
    ("rule-not-then", "then k is L", "then k is not L", "RuleBlock.rule[1].then", "not L"),
    (
        "lock-previous",
        "lock-previous: false",
        "lock-previous: true",
        "k.lock-previous",
        "lock-previous",
    ),
    ("range", "  range: 0 1\n", "  range: 0\n", "e.range", "  range: 0\n"),
    ("two-engines", "Engine: t", "Engine: t\nEngine: u", "Engine", "Engine: u"),
]


def _check(tmp_path, name, base, old, new, key, marker, reader):
    assert old in base, old
    text = base.replace(old, new, 1)
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(FuzzyFileError) as info:
        reader(path)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.path == str(path)
    assert err.field == key, (err.field, str(err))
    assert str(err).startswith(f"{path}:")
    if marker is not None:
        assert err.line == _line_of(text, marker.split("\n")[0]), (err.line, str(err))
        assert str(err).startswith(f"{path}:{err.line}: ")


@pytest.mark.parametrize("case", FIS_CASES, ids=[c[0] for c in FIS_CASES])
def test_bad_fis(tmp_path, case):
    name, old, new, key, marker = case
    _check(tmp_path, f"{name}.fis", FIS, old, new, key, marker, FuzzyGain.from_fis)


@pytest.mark.parametrize("case", FLL_CASES, ids=[c[0] for c in FLL_CASES])
def test_bad_fll(tmp_path, case):
    name, old, new, key, marker = case
    _check(tmp_path, f"{name}.fll", FLL, old, new, key, marker, FuzzyGain.from_fll)


def test_good_bases_read(tmp_path):
    (tmp_path / "a.fis").write_text(FIS)
    (tmp_path / "a.fll").write_text(FLL)
    g = FuzzyGain.from_fis(tmp_path / "a.fis")
    assert g.rules[1].negated == (False, True) and g.rules[1].connective == "or"
    h = FuzzyGain.from_fll(tmp_path / "a.fll")
    assert h.rules[1].negated == (True,) and h.rules[1].weight == 0.5


@pytest.mark.parametrize("suffix", ["fis", "fll"])
def test_whole_file_errors(tmp_path, suffix, monkeypatch):
    reader = getattr(FuzzyGain, f"from_{suffix}")
    base = FIS if suffix == "fis" else FLL
    bad = tmp_path / f"bad.{suffix}"
    bad.write_bytes(base.encode()[:200] + b"\xff\xfe" + base.encode()[200:])
    with pytest.raises(FuzzyFileError, match="not UTF-8") as info:
        reader(bad)
    assert info.value.line == base.encode()[:200].count(b"\n") + 1
    assert info.value.field == "encoding"
    trunc = tmp_path / f"trunc.{suffix}"
    trunc.write_text(base[: len(base) // 2])
    with pytest.raises(FuzzyFileError) as info:
        reader(trunc)
    assert info.value.path == str(trunc) and info.value.field
    monkeypatch.setattr(_describe, "MAX_BYTES", 100)
    big = tmp_path / f"big.{suffix}"
    big.write_text(base)
    with pytest.raises(FuzzyFileError, match="more than the 100"):
        reader(big)
    with pytest.raises(FuzzyFileError, match="cannot read"):
        reader(tmp_path / f"missing.{suffix}")
