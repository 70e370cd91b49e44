"""The package's one numpy → JSON encoder (results, checkpoints, fingerprints)."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

__all__ = ["from_tagged", "to_jsonable"]


def to_jsonable(obj: Any, *, tagged: bool = False) -> Any:
    """Recursively turn numpy arrays/scalars and tuples into JSON-friendly Python values.

    Objects with a ``to_dict()`` method are replaced by its result, dataclass instances
    by a dict of their fields; anything else unknown becomes its ``repr``. With
    ``tagged=True`` arrays become ``{"__ndarray__": list, "dtype": name}`` so that
    :func:`from_tagged` restores them exactly (a generator state's ``uint32`` words).
    """
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    if isinstance(obj, np.ndarray):
        return {"__ndarray__": obj.tolist(), "dtype": str(obj.dtype)} if tagged else obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v, tagged=tagged) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v, tagged=tagged) for v in obj]
    to_dict = getattr(obj, "to_dict", None)
    if callable(to_dict):
        return to_jsonable(to_dict(), tagged=tagged)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {
            f.name: to_jsonable(getattr(obj, f.name), tagged=tagged)
            for f in dataclasses.fields(obj)
        }
    return repr(obj)


def from_tagged(obj: Any) -> Any:
    """Inverse of ``to_jsonable(obj, tagged=True)`` for dicts of arrays and scalars."""
    if isinstance(obj, dict):
        if "__ndarray__" in obj:
            return np.array(obj["__ndarray__"], dtype=obj["dtype"])
        return {k: from_tagged(v) for k, v in obj.items()}
    return obj
