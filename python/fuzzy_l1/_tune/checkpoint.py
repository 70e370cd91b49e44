"""Atomic JSON checkpoints for :func:`fuzzy_l1.optimize`.

A checkpoint is one JSON object::

    {"format": "fuzzy_l1.checkpoint", "version": 1, "fingerprint": {...}, "payload": {...}}

``fingerprint`` describes the run settings that must match for a resume to be valid
(population, bounds, PSO constants, problem identity); ``payload`` is whatever the
optimiser needs to continue (swarm state including the RNG, history, counters).
JSON is used because Python writes floats with ``repr``, which round-trips float64
exactly, so a resumed run is bit-identical to an uninterrupted one.

Writes are atomic: the text goes to a temporary file in the same directory, is flushed
and fsynced, then :func:`os.replace`-d over the target. A crash or Ctrl-C at any point
leaves either the previous checkpoint or the new one, never a partial file.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from ..errors import CheckpointError

__all__ = [
    "CHECKPOINT_FORMAT",
    "CHECKPOINT_VERSION",
    "check_fingerprint",
    "load_checkpoint",
    "save_checkpoint",
]

CHECKPOINT_FORMAT = "fuzzy_l1.checkpoint"
CHECKPOINT_VERSION = 1


def _canonical(obj: Any) -> Any:
    """The value as it reads back from JSON (tuples -> lists, etc.), for comparisons."""
    return json.loads(json.dumps(obj))


def save_checkpoint(
    path: str | os.PathLike[str], fingerprint: dict[str, Any], payload: dict[str, Any]
) -> None:
    """Atomically write ``fingerprint`` and ``payload`` (JSON-serialisable) to ``path``."""
    target = Path(path)
    doc = {
        "format": CHECKPOINT_FORMAT,
        "version": CHECKPOINT_VERSION,
        "fingerprint": fingerprint,
        "payload": payload,
    }
    try:
        text = json.dumps(doc, separators=(",", ":"))
    except (TypeError, ValueError) as exc:
        raise CheckpointError(
            f"checkpoint state is not JSON-serialisable: {exc}", "checkpoint"
        ) from exc
    directory = target.parent if str(target.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        # Also on KeyboardInterrupt: drop the temp file, the old checkpoint is intact.
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    _fsync_dir(directory)


def _fsync_dir(directory: Path) -> None:
    # Makes the rename itself durable on POSIX; not possible (nor needed) on Windows.
    try:
        dfd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)


def load_checkpoint(
    path: str | os.PathLike[str],
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Read ``path`` and return ``(fingerprint, payload)``.

    Raises :class:`~fuzzy_l1.errors.CheckpointError` (field ``"checkpoint"``) if the
    file is unreadable, not valid JSON, not a fuzzy_l1 checkpoint, or of another version.
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise CheckpointError(f"cannot read checkpoint {str(path)!r}: {exc}", "checkpoint") from exc
    try:
        doc = json.loads(text)
    except ValueError as exc:
        raise CheckpointError(f"checkpoint {str(path)!r} is corrupt: {exc}", "checkpoint") from exc
    if not isinstance(doc, dict) or doc.get("format") != CHECKPOINT_FORMAT:
        raise CheckpointError(f"{str(path)!r} is not a fuzzy_l1 checkpoint", "checkpoint")
    if doc.get("version") != CHECKPOINT_VERSION:
        raise CheckpointError(
            f"checkpoint {str(path)!r} has format version {doc.get('version')!r}; "
            f"this fuzzy_l1 reads version {CHECKPOINT_VERSION}",
            "checkpoint",
        )
    fingerprint, payload = doc.get("fingerprint"), doc.get("payload")
    if not isinstance(fingerprint, dict) or not isinstance(payload, dict):
        raise CheckpointError(
            f"checkpoint {str(path)!r} is corrupt: missing sections", "checkpoint"
        )
    return fingerprint, payload


def check_fingerprint(stored: dict[str, Any], expected: dict[str, Any], path: str = "") -> None:
    """Raise :class:`~fuzzy_l1.errors.CheckpointError` naming the settings that differ.

    A key that is ``None`` on either side (e.g. a seed that is unknown because a
    Generator was passed) is not compared.
    """
    exp = _canonical(expected)
    differ = sorted(
        k
        for k in set(stored) | set(exp)
        if exp.get(k) is not None and stored.get(k) is not None and stored.get(k) != exp.get(k)
    )
    if differ:
        raise CheckpointError(
            f"checkpoint {path!r} was written by a run with different settings: {', '.join(differ)}",
            "checkpoint",
        )
