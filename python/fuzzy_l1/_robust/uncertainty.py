"""``Uncertainty``: distributions over dotted scenario paths, and scenarios drawn from it.

A path names a field of :class:`~fuzzy_l1.Scenario` and its parts, as the scenario's own
errors do: ``plant.input_channel.gain`` (the true input gain ω), ``plant.nonlinearity_weights``
or one entry of it, ``plant.nonlinearity_weights[1]``, ``plant.unmodeled.num``,
``reference.amplitude``, ``plant`` (a whole :class:`~fuzzy_l1.Plant`), and ``scenario``
(a whole scenario, applied before the other paths). Every draw is built with
``dataclasses.replace``, so it is validated like any other scenario.
"""

from __future__ import annotations

import dataclasses
import os
import re
import tomllib
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from .._model.scenario import Scenario
from ..errors import ConfigError, DrawError, FuzzyL1Error, OutOfRangeError, ScenarioFileError
from .distributions import Distribution, distribution_from_spec

__all__ = ["Draws", "Uncertainty", "WHOLE_SCENARIO"]

#: The path whose values replace the whole scenario.
WHOLE_SCENARIO = "scenario"
_PART = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")
#: Cap on resampling, per draw, so that an uncertainty that is almost always invalid fails.
MAX_RESAMPLE = 100
#: The path of the sensor noise's seed, drawn per sample unless the uncertainty names it.
NOISE_SEED = "sensor.noise.seed"

Part = str | int


def _parse(path: str) -> tuple[Part, ...]:
    """``"plant.nonlinearity_weights[1]"`` → ``("plant", "nonlinearity_weights", 1)``."""
    if not isinstance(path, str) or not path:
        raise ConfigError(f"uncertainty: a path must be a non-empty string, got {path!r}", "path")
    parts: list[Part] = []
    for piece in path.split("."):
        m = _PART.match(piece)
        if m is None:
            raise ConfigError(f"{path}: {piece!r} is not a field name or name[index]", path)
        parts.append(m.group(1))
        parts.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
    return tuple(parts)


def _dataclass_of(hint: Any) -> type | None:
    """The dataclass a field annotation holds (``Unmodeled | None`` → ``Unmodeled``)."""
    for t in (hint, *typing.get_args(hint)):
        if isinstance(t, type) and dataclasses.is_dataclass(t):
            return t
    return None


def _check_path(path: str, parts: tuple[Part, ...]) -> None:
    """Walks the scenario's field types; an unknown field is a :class:`ConfigError`."""
    cls: type | None = Scenario
    for i, part in enumerate(parts):
        if isinstance(part, int):
            cls = None  # an entry of a tuple: nothing below it to check
            continue
        if cls is None:
            raise ConfigError(f"{path}: {part!r} is below a plain value", path)
        hints = typing.get_type_hints(cls)
        names = [f.name for f in dataclasses.fields(cls)]
        if part not in names:
            where = ".".join(str(p) for p in parts[:i]) or "scenario"
            raise ConfigError(
                f"{path}: {where} has no field {part!r} (fields: {', '.join(names)})", path
            )
        cls = _dataclass_of(hints[part])


def _replace(obj: Any, tree: dict[Part, Any], prefix: str) -> Any:
    """``obj`` with the changes of ``tree`` (part → value or sub-tree), one ``replace`` per
    object so that each is validated once."""
    if isinstance(obj, tuple):
        items = list(obj)
        for part, sub in tree.items():
            if not isinstance(part, int) or part >= len(items):
                raise OutOfRangeError(
                    f"{prefix}[{part}]: index out of range (length {len(items)})", prefix
                )
            items[part] = (
                _replace(items[part], sub, f"{prefix}[{part}]") if isinstance(sub, dict) else sub
            )
        return tuple(items)
    if obj is None or not dataclasses.is_dataclass(obj):
        raise ConfigError(
            f"{prefix}: is {obj!r} in this scenario, nothing to vary below it", prefix
        )
    # A default spelled as None (``plant.x0``) is filled in so that one entry can vary.
    filled = getattr(obj, "filled", None)
    changes = {
        str(part): _replace(
            filled(str(part)) if filled else getattr(obj, str(part)),
            sub,
            f"{prefix}.{part}".lstrip("."),
        )
        if isinstance(sub, dict)
        else sub
        for part, sub in tree.items()
    }
    return dataclasses.replace(obj, **changes)  # type: ignore[type-var]


@dataclass(frozen=True)
class Draws:
    """``n`` drawn scenarios and the values behind them.

    ``values[path]`` holds the ``n`` values of each path, in draw order; ``resampled`` is
    how many invalid draws were replaced (``on_invalid="resample"``)."""

    scenarios: tuple[Scenario, ...]
    values: dict[str, list[Any]]
    resampled: int = 0


class Uncertainty:
    """Distributions over scenario paths: ``Uncertainty({"plant.input_channel.gain":
    Uniform(0.5, 2.0), "reference.amplitude": Normal(1.0, 0.1)})``.

    Values are given as :class:`~fuzzy_l1.robust.Distribution` instances or their spec form
    (see :func:`~fuzzy_l1.robust.distribution_from_spec`: a number is fixed, a list is a
    uniform choice, ``{"uniform": [lo, hi]}`` …). Paths and parameters are checked here;
    errors name the path. Draw ``i`` samples the paths in the order given.
    """

    def __init__(self, spec: Mapping[str, Any]) -> None:
        if not isinstance(spec, Mapping) or not spec:
            raise ConfigError(
                "uncertainty: expected a non-empty {path: distribution}", "uncertainty"
            )
        self.paths: tuple[str, ...] = tuple(spec)
        self._parts = {p: _parse(p) for p in self.paths}
        for p, parts in self._parts.items():
            if p != WHOLE_SCENARIO:
                _check_path(p, parts)
        self.distributions: dict[str, Distribution] = {}
        for p in self.paths:
            d = distribution_from_spec(spec[p], p)
            d.check(p)
            self.distributions[p] = d

    def __repr__(self) -> str:
        return f"Uncertainty({self.distributions!r})"

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Uncertainty:
        """The ``[uncertainty]`` table of a scenario file (docs/SCENARIO_FILES.md); a file
        without one, or one that cannot be read, raises
        :class:`~fuzzy_l1.errors.ScenarioFileError` naming the file."""
        p = str(path)
        try:
            with open(path, "rb") as f:
                doc = tomllib.load(f)
        except (OSError, tomllib.TOMLDecodeError) as exc:
            raise ScenarioFileError(f"{p}: {exc}", path=p) from None
        table = doc.get("uncertainty")
        if not isinstance(table, dict):
            raise ScenarioFileError(f"{p}: no [uncertainty] table", "uncertainty", p)
        return cls(table)

    def to_dict(self) -> dict[str, Any]:
        """``{path: spec}`` (JSON-friendly where the values are)."""
        return {p: d.to_dict() for p, d in self.distributions.items()}

    def draw_values(self, rng: np.random.Generator, index: int) -> dict[str, Any]:
        """One value per path, for draw number ``index``."""
        return {p: self.distributions[p].sample(rng, index) for p in self.paths}

    def apply(self, scenario: Scenario, values: Mapping[str, Any]) -> Scenario:
        """``scenario`` with ``values`` set (``{path: value}``), validated; an invalid
        result raises :class:`~fuzzy_l1.errors.DrawError` naming the path."""
        base = values.get(WHOLE_SCENARIO, scenario)
        if not isinstance(base, Scenario):
            raise ConfigError(
                f"{WHOLE_SCENARIO}: values must be Scenarios, got {base!r}", WHOLE_SCENARIO
            )
        tree: dict[Part, Any] = {}
        for p, v in values.items():
            if p == WHOLE_SCENARIO:
                continue
            parts = self._parts[p]
            node = tree
            for part in parts[:-1]:
                node = node.setdefault(part, {})
            node[parts[-1]] = v
        if not tree:
            return base
        try:
            out = _replace(base, tree, "")
        except FuzzyL1Error as exc:
            raise DrawError(self._blame(exc, values), self._field(exc)) from exc
        return typing.cast(Scenario, out)

    def _field(self, exc: FuzzyL1Error) -> str:
        """The path an error from the scenario's checks points at (else the first path)."""
        f = exc.field or ""

        def below(a: str, b: str) -> bool:  # a is b or a part of it
            return a == b or a.startswith(b + ".") or a.startswith(b + "[")

        for p in self.paths:
            if f and (below(f, p) or below(p, f)):
                return p
        return self.paths[0]

    def _blame(self, exc: FuzzyL1Error, values: Mapping[str, Any]) -> str:
        shown = ", ".join(f"{p} = {v!r}" for p, v in values.items() if p != WHOLE_SCENARIO)
        return f"{self._field(exc)}: the draw ({shown}) gives an invalid scenario: {exc}"

    def sample(
        self,
        scenario: Scenario,
        n: int,
        rng: np.random.Generator,
        on_invalid: Literal["raise", "resample"] = "raise",
    ) -> Draws:
        """``n`` scenarios drawn from ``scenario``; with ``on_invalid="resample"`` an invalid
        draw is drawn again (up to ``MAX_RESAMPLE`` times) and counted.

        When the scenario has sensor noise and the uncertainty does not name
        ``sensor.noise.seed``, draw ``i`` gets its own noise seed, a function of the
        scenario's seed and ``i`` alone (``rng`` is not consumed, so the other paths draw
        the same values as without noise)."""
        if on_invalid not in ("raise", "resample"):
            raise ConfigError(
                f"on_invalid: {on_invalid!r} is not 'raise' or 'resample'", "on_invalid"
            )
        scenarios: list[Scenario] = []
        values: dict[str, list[Any]] = {p: [] for p in self.paths}
        resampled = 0
        for i in range(n):
            for attempt in range(MAX_RESAMPLE + 1):
                v = self.draw_values(rng, i)
                try:
                    sc = self.apply(scenario, v)
                    break
                except DrawError:
                    if on_invalid == "raise" or attempt == MAX_RESAMPLE:
                        raise
                    resampled += 1
            scenarios.append(self._reseed(sc, i))
            for p in self.paths:
                values[p].append(v[p])
        return Draws(tuple(scenarios), values, resampled)

    def _reseed(self, sc: Scenario, index: int) -> Scenario:
        """``sc`` with the noise seed of draw ``index`` (unchanged without noise, or when
        the seed is one of the paths)."""
        noise = sc.sensor.noise
        if noise is None or NOISE_SEED in self.paths:
            return sc
        seed = int(np.random.SeedSequence((noise.seed, index)).generate_state(1, np.uint64)[0])
        sensor = dataclasses.replace(sc.sensor, noise=dataclasses.replace(noise, seed=seed))
        return dataclasses.replace(sc, sensor=sensor)
