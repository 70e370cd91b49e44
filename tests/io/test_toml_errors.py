"""Bad scenario files: each gives a typed error (a FuzzyL1Error and a ValueError) whose
message starts with the file and whose ``field`` is the key to fix; none crashes."""

from __future__ import annotations

import subprocess
import sys

import pytest

import fuzzy_l1 as f
from fuzzy_l1 import errors as E

BASE = f.paper_case_path(2).read_text(encoding="utf-8")


def _edit(*pairs: tuple[str, str]) -> str:
    text = BASE
    for old, new in pairs:
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


TRI_VS = '{ label = "VS", kind = "triangle", params = [0.0, 0.08, 0.25] }'
CASES = [
    # (id, file text, error class, field)
    (
        "toml_syntax",
        _edit(('name = "paper case 2"', 'name = "paper case 2')),
        E.ScenarioFileError,
        None,
    ),
    (
        "unknown_top_key",
        _edit(("t_end = 8.0", "t_end = 8.0\ntend = 8.0")),
        E.ScenarioFileError,
        "tend",
    ),
    ("unknown_section", BASE + "\n[plnt]\nA = 1\n", E.ScenarioFileError, "plnt"),
    (
        "unknown_plant_key",
        _edit(("b = [0.0, 1.0]", "b = [0.0, 1.0]\nB = [0.0, 1.0]")),
        E.ScenarioFileError,
        "plant.B",
    ),
    (
        "key_not_used_by_kind",
        _edit(("omega_a = 75.0", "omega_a = 75.0\ngain = 2.0")),
        E.ScenarioFileError,
        "plant.input_channel.gain",
    ),
    (
        "unknown_channel_kind",
        _edit(('kind = "lag"', 'kind = "delay"')),
        E.ScenarioFileError,
        "plant.input_channel.kind",
    ),
    (
        "A_wrong_shape",
        _edit(("    [0.0, 0.0],\n]", "    [0.0, 0.0],\n    [0.0, 0.0],\n]")),
        E.ShapeError,
        "plant.A",
    ),
    (
        "A_not_numbers",
        _edit(("A = [\n    [0.0, 1.0],\n    [0.0, 0.0],\n]", 'A = "identity"')),
        E.ShapeError,
        "plant.A",
    ),
    (
        "non_hurwitz_poles",
        _edit(("[-21.0, 0.743],\n    [-21.0, -0.743]", "[21.0, 0.743],\n    [21.0, -0.743]")),
        E.DesignError,
        "plant",
    ),
    ("uncontrollable_pair", _edit(("b = [0.0, 1.0]", "b = [1.0, 0.0]")), E.DesignError, "plant"),
    ("velocity_output", _edit(("c = [1.0, 0.0]", "c = [0.0, 1.0]")), E.DesignError, "plant.c"),
    (
        "poles_and_km",
        _edit(("c = [1.0, 0.0]", "c = [1.0, 0.0]\nkm = [441.0, 42.0]")),
        E.ConfigError,
        "plant.poles",
    ),
    (
        "poles_not_pairs",
        _edit(
            ("poles = [\n    [-21.0, 0.743],\n    [-21.0, -0.743],\n]", "poles = [-21.0, -21.0]")
        ),
        E.ScenarioFileError,
        "plant.poles",
    ),
    (
        "unordered_input_mf",
        _edit((TRI_VS, '{ label = "VS", kind = "triangle", params = [0.25, 0.08, 0.0] }')),
        E.ConfigError,
        "fuzzy",
    ),
    (
        "rule_unknown_label",
        _edit(('    ["VL", "VL", "VL", "VL", "L"],', '    ["XL", "VL", "VL", "VL", "L"],')),
        E.ConfigError,
        "fuzzy.rules[0][0]",
    ),
    (
        "rule_table_shape",
        _edit(('    ["L", "S", "VS", "VS", "Z"],\n', "")),
        E.ShapeError,
        "fuzzy.rules",
    ),
    (
        "rule_rows_not_terms",
        _edit(
            ('rule_rows = ["VL", "L", "S", "VS", "Z"]', 'rule_rows = ["VL", "L", "S", "VS", "VS"]')
        ),
        E.ConfigError,
        "fuzzy.rule_rows",
    ),
    (
        "expr_syntax",
        _edit(('nonlinearity = "paper2"', 'nonlinearity = "2*x1^2 +"')),
        E.ConfigError,
        "plant.nonlinearity",
    ),
    (
        "expr_x_beyond_n",
        _edit(('nonlinearity = "paper2"', 'nonlinearity = "x1*x3 + z"')),
        E.ConfigError,
        "plant.nonlinearity",
    ),
    (
        "drive_unknown_variable",
        _edit(('drive = "paper2"', 'drive = "x1*sin(w*t)"')),
        E.ConfigError,
        "plant.unmodeled.drive",
    ),
    (
        "nonlinearity_not_string",
        _edit(('nonlinearity = "paper2"', "nonlinearity = 3")),
        E.ScenarioFileError,
        "plant.nonlinearity",
    ),
    (
        "reference_kind",
        _edit(('kind = "cosine"', 'kind = "ramp"')),
        E.ScenarioFileError,
        "reference.kind",
    ),
    (
        "square_rise_too_long",
        _edit(
            (
                'kind = "cosine"\namplitude = 1.0\nomega = 0.5\nphase = 0.0\noffset = 0.0',
                'kind = "square"\nperiod = 2.0\nrise = 1.5',
            )
        ),
        E.OutOfRangeError,
        "reference.rise",
    ),
    (
        "csv_missing",
        _edit(
            (
                'kind = "cosine"\namplitude = 1.0\nomega = 0.5\nphase = 0.0\noffset = 0.0',
                'kind = "sampled"\nfile = "nowhere.csv"',
            )
        ),
        E.ScenarioFileError,
        "reference.file",
    ),
    (
        "sample_not_multiple",
        _edit(("sample_dt = 0.01", "sample_dt = 0.010005")),
        E.ConfigError,
        "sample_dt",
    ),
    ("t_end_string", _edit(("t_end = 8.0", 't_end = "long"')), E.ConfigError, "t_end"),
    (
        "omega_lower_zero",
        _edit(("omega_bounds = [0.1, 10.0]", "omega_bounds = [0.0, 10.0]")),
        E.OutOfRangeError,
        "l1.omega_bounds",
    ),
    (
        "multirate_ratio",
        _edit(("ratio = 2.7", "ratio = 3.5")),
        E.OutOfRangeError,
        "integrator.ratio",
    ),
    (
        "output_family",
        _edit(('family = "paper"', 'family = "custom"')),
        E.ScenarioFileError,
        "fuzzy.output.family",
    ),
    (
        "output_params_short",
        _edit(("2.75, 0.0, 1.0]\n", "2.75, 0.0]\n")),
        E.ShapeError,
        "fuzzy.output.params",
    ),
    (
        "pso_bounds_shape",
        _edit(("vmax_divisor = 10.0", "vmax_divisor = 10.0\nbounds = [[0.0, 1.0]]")),
        E.ConfigError,
        "pso.bounds",
    ),
    (
        "pso_particles",
        _edit(("n_particles = 150", "n_particles = 1")),
        E.OutOfRangeError,
        "pso.n_particles",
    ),
    (
        "pso_unknown_key",
        _edit(("n_particles = 150", "n_particles = 150\nswarm = 3")),
        E.ScenarioFileError,
        "pso.swarm",
    ),
    ("format_version", _edit(("format = 1", "format = 2")), E.ScenarioFileError, "format"),
    ("missing_plant", 'format = 1\n[reference]\nkind = "cosine"\n', E.ScenarioFileError, "plant"),
    ("empty_file", "", E.ScenarioFileError, "plant"),
]


@pytest.mark.parametrize(("name", "text", "cls", "field"), CASES, ids=[c[0] for c in CASES])
def test_bad_file_names_file_and_key(tmp_path, name, text, cls, field):
    path = tmp_path / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(cls) as info:
        f.load_experiment(path)
    exc = info.value
    assert isinstance(exc, f.FuzzyL1Error) and isinstance(exc, ValueError)
    assert str(exc).startswith(str(path)), str(exc)
    assert getattr(exc, "path", None) == str(path)
    if field is not None:
        assert exc.field is not None and exc.field.startswith(field), (exc.field, str(exc))
        assert field in str(exc)
    else:
        assert "line" in str(exc)
    with pytest.raises(cls):  # the scenario alone reads the whole file too
        f.Scenario.from_toml(path)


def test_messages_say_what_is_allowed(tmp_path):
    path = tmp_path / "x.toml"
    path.write_text(_edit(("t_end = 8.0", "t_end = 8.0\ntend = 8.0")), encoding="utf-8")
    with pytest.raises(E.ScenarioFileError, match="allowed here: format, name, t_end"):
        f.load_experiment(path)
    path.write_text(_edit(("omega_a = 75.0", "omega_a = 75.0\ngain = 2.0")), encoding="utf-8")
    with pytest.raises(
        E.ScenarioFileError, match=r"not used by kind 'lag' \(its keys: kind, omega_a\)"
    ):
        f.load_experiment(path)
    path.write_text(
        _edit(('nonlinearity = "paper2"', 'nonlinearity = "2*x1^2 +"')), encoding="utf-8"
    )
    with pytest.raises(E.ConfigError, match="column 9"):
        f.load_experiment(path)


def test_not_utf8_and_missing_file(tmp_path):
    path = tmp_path / "bin.toml"
    path.write_bytes(b'name = "\xff\xfe"\n')
    with pytest.raises(E.ScenarioFileError, match="bin.toml"):
        f.load_experiment(path)
    with pytest.raises(E.ScenarioFileError, match="cannot read"):
        f.load_experiment(tmp_path / "nope.toml")


def test_cannot_write_an_ignored_field():
    sc = f.paper_scenario(1, t_end=0.5)
    import dataclasses

    odd = dataclasses.replace(sc, reference=f.Reference(value=3.0))
    with pytest.raises(E.ConfigError, match="reference.value = 3.0 is not used by kind 'cosine'"):
        odd.to_toml()


def test_hostile_files_do_not_crash_the_interpreter(tmp_path):
    nasty = [
        _edit(
            ('nonlinearity = "paper2"', 'nonlinearity = "' + "(" * 3000 + "x1" + ")" * 3000 + '"')
        ),
        _edit(('nonlinearity = "paper2"', 'nonlinearity = "' + "-" * 3000 + 'x1"')),
        _edit(("b = [0.0, 1.0]", "b = [" + ", ".join(["0.0"] * 40) + "]")),
        "a = [" * 50 + "]" * 50,
    ]
    for i, text in enumerate(nasty):
        p = tmp_path / f"n{i}.toml"
        p.write_text(text, encoding="utf-8")
    code = (
        "import sys, fuzzy_l1\n"
        "for p in sys.argv[1:]:\n"
        "    try:\n"
        "        fuzzy_l1.load_experiment(p)\n"
        "    except fuzzy_l1.FuzzyL1Error as e:\n"
        "        print('ok', type(e).__name__)\n"
    )
    files = [str(tmp_path / f"n{i}.toml") for i in range(len(nasty))]
    out = subprocess.run(
        [sys.executable, "-c", code, *files], capture_output=True, text=True, timeout=60
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.count("ok") == len(nasty), out.stdout + out.stderr
