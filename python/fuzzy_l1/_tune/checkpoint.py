"""Atomic, checksummed, fingerprinted JSON checkpoints for :func:`fuzzy_l1.optimize`.

A checkpoint is one JSON object, keys in this order::

    {"format": "fuzzy_l1.checkpoint", "version": 2, "sha256": "...",
     "fingerprint": {...}, "payload": {...}}

``fingerprint`` describes the run settings that must match for a resume to be valid
(population, bounds, PSO constants, problem identity); ``payload`` is whatever the
optimiser needs to continue (swarm state including the RNG, history, counters).
``sha256`` is the SHA-256 of the canonical JSON text of ``{"fingerprint", "payload"}``
(sorted keys, no spaces), so any change of a value is found on reading. JSON is used
because Python writes floats with ``repr``, which round-trips float64 exactly, so a
resumed run is bit-identical to an uninterrupted one.

Writes are atomic (:func:`fuzzy_l1._files.atomic_write`): a crash, ``kill -9`` or Ctrl-C
at any point leaves either the previous checkpoint or the new one, never a partial file.
Only a regular file that starts like a checkpoint of this library is ever replaced;
:func:`check_checkpoint_path` refuses anything else before the run does any work.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

from .._files import atomic_write, check_output_file, head_bytes, read_json
from .._limits import MAX_DATA_FILE_BYTES
from ..errors import CheckpointError

__all__ = [
    "CHECKPOINT_FORMAT",
    "CHECKPOINT_VERSION",
    "check_checkpoint_path",
    "check_fingerprint",
    "is_checkpoint_file",
    "load_checkpoint",
    "save_checkpoint",
]

CHECKPOINT_FORMAT = "fuzzy_l1.checkpoint"
CHECKPOINT_VERSION = 2
#: How every checkpoint this library writes begins (any version).
_MAGIC = b'{"format":"' + CHECKPOINT_FORMAT.encode() + b'"'


def _error(message: str) -> CheckpointError:
    return CheckpointError(message, "checkpoint")


def _canonical(obj: Any) -> Any:
    """The value as it reads back from JSON (tuples -> lists, etc.), for comparisons."""
    return json.loads(json.dumps(obj))


def checksum(fingerprint: dict[str, Any], payload: dict[str, Any]) -> str:
    """SHA-256 (hex) of the canonical JSON of the two sections."""
    text = json.dumps(
        {"fingerprint": fingerprint, "payload": payload},
        sort_keys=True,
        separators=(",", ":"),
        allow_nan=False,
    )
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def is_checkpoint_file(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` is a regular file that begins like a fuzzy_l1 checkpoint."""
    return head_bytes(path, len(_MAGIC)) == _MAGIC


def check_checkpoint_path(path: str | os.PathLike[str]) -> Path:
    """Refuse, before any work, a checkpoint path that cannot be written or that holds
    something other than a fuzzy_l1 checkpoint (see :func:`fuzzy_l1._files.check_output_file`)."""
    return check_output_file(
        path, lambda m: _error(f"checkpoint: {m}"), is_checkpoint_file, "fuzzy_l1 checkpoint"
    )


def save_checkpoint(
    path: str | os.PathLike[str], fingerprint: dict[str, Any], payload: dict[str, Any]
) -> None:
    """Atomically write ``fingerprint`` and ``payload`` (JSON-serialisable, finite) to
    ``path``, refusing to replace a file that is not a checkpoint."""
    target = check_checkpoint_path(path)
    try:
        fingerprint, payload = _canonical(fingerprint), _canonical(payload)
        doc = {
            "format": CHECKPOINT_FORMAT,
            "version": CHECKPOINT_VERSION,
            "sha256": checksum(fingerprint, payload),
            "fingerprint": fingerprint,
            "payload": payload,
        }
        text = json.dumps(doc, separators=(",", ":"), allow_nan=False)
    except (TypeError, ValueError, RecursionError) as exc:
        raise _error(f"checkpoint state is not JSON-serialisable: {exc}") from exc
    atomic_write(target, text.encode("utf-8"))


def load_checkpoint(
    path: str | os.PathLike[str],
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Read ``path`` and return ``(fingerprint, payload)``.

    Raises :class:`~fuzzy_l1.errors.CheckpointError` (field ``"checkpoint"``) if the
    file is not a regular file, over the size limit, not valid JSON, not a fuzzy_l1
    checkpoint, of another version, or its checksum does not match its content.
    """
    name = str(path)
    doc = read_json(path, MAX_DATA_FILE_BYTES, lambda m: _error(f"checkpoint: {m}"))
    if not isinstance(doc, dict) or doc.get("format") != CHECKPOINT_FORMAT:
        raise _error(f"{name!r} is not a fuzzy_l1 checkpoint")
    if doc.get("version") != CHECKPOINT_VERSION:
        raise _error(
            f"checkpoint {name!r} has format version {doc.get('version')!r}; "
            f"this fuzzy_l1 reads version {CHECKPOINT_VERSION}"
        )
    if set(doc) != {"format", "version", "sha256", "fingerprint", "payload"}:
        raise _error(f"checkpoint {name!r} is corrupt: unexpected sections {sorted(doc)}")
    fingerprint, payload = doc["fingerprint"], doc["payload"]
    if not isinstance(fingerprint, dict) or not isinstance(payload, dict):
        raise _error(f"checkpoint {name!r} is corrupt: missing sections")
    try:
        expected = checksum(fingerprint, payload)
    except ValueError as exc:  # NaN or infinity in the content
        raise _error(f"checkpoint {name!r} is corrupt: {exc}") from None
    if doc["sha256"] != expected:
        raise _error(f"checkpoint {name!r} is corrupt: its checksum does not match its content")
    return fingerprint, payload


def check_fingerprint(stored: dict[str, Any], expected: dict[str, Any], path: str = "") -> None:
    """Raise :class:`~fuzzy_l1.errors.CheckpointError` naming the settings that differ.

    The fingerprint is complete: the stored one must have exactly the expected keys, and
    every value must be equal, ``None`` included (a stored ``None`` where a value is
    expected is a difference). The one exception is an expected ``seed`` of ``None`` (a
    Generator or fresh entropy was passed): the stored seed is then not compared, since
    the resumed swarm takes its generator from the checkpoint.
    """
    exp = _canonical(expected)
    differ = sorted(
        k
        for k in set(stored) | set(exp)
        if k not in stored
        or k not in exp
        or (stored[k] != exp[k] and not (k == "seed" and exp[k] is None))
    )
    if differ:
        raise _error(
            f"checkpoint {path!r} was written by a run with different settings: {', '.join(differ)}"
        )
