"""The export folder: written only when it is missing, empty, or holds nothing but files an
earlier export wrote there, unchanged.

An export ends with a manifest (:data:`MANIFEST`, JSON) listing every file it wrote with
its SHA-256. Before a new export writes a byte, the folder is walked: any file or folder
the manifest does not list, a listed file whose content no longer matches its hash (it was
edited by hand), a link or a special file is an :class:`~fuzzy_l1.errors.OutputError`
naming the field, and nothing is written or removed. Files of the earlier export that the
new one does not write again are removed after the new ones are in place. Each file is
written atomically (:func:`~fuzzy_l1._files.atomic_write`), the manifest last, so an
interrupted export leaves a folder a rerun accepts or refuses, never one it half trusts.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
from collections.abc import Mapping
from pathlib import Path, PurePosixPath

from .._files import atomic_write, check_output_dir
from ..errors import OutputError

__all__ = ["MANIFEST", "check_export", "write_export"]

#: The manifest's file name, written last into the export folder.
MANIFEST = "fuzzy_l1_export.json"
_FORMAT = "fuzzy_l1 export manifest 1"


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _error(field: str, message: str) -> OutputError:
    return OutputError(f"{field}: {message}", field)


def _read_manifest(root: Path, field: str) -> dict[str, str]:
    """The files (relative POSIX path → SHA-256) the manifest in ``root`` lists."""
    path = root / MANIFEST
    try:
        if not stat.S_ISREG(os.lstat(path).st_mode):
            raise _error(field, f"{str(path)!r} is not a regular file")
        doc = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise _error(field, f"{str(path)!r} is not an export manifest ({exc})") from None
    files = doc.get("files") if isinstance(doc, dict) else None
    if doc.get("format") != _FORMAT or not isinstance(files, dict):
        raise _error(field, f"{str(path)!r} is not a fuzzy_l1 export manifest")
    if not all(isinstance(k, str) and isinstance(v, str) for k, v in files.items()):
        raise _error(field, f"{str(path)!r} is not a fuzzy_l1 export manifest")
    return files


def _entries(root: Path) -> list[tuple[str, os.stat_result]]:
    """Every path under ``root`` (relative, POSIX), links not followed."""
    found = []
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        for name in dirnames + filenames:
            full = Path(dirpath) / name
            found.append((full.relative_to(root).as_posix(), os.lstat(full)))
    return found


def _check_ours(root: Path, field: str) -> dict[str, str]:
    """The earlier export's files in ``root``; the typed error when anything else is there."""
    entries = _entries(root)
    if not entries:
        return {}
    names = {rel for rel, _ in entries}
    if MANIFEST not in names:
        shown = ", ".join(sorted(names)[:3])
        raise _error(
            field,
            f"folder {str(root)!r} holds files not written by fuzzy_l1 ({shown}); "
            "export into a new or empty folder",
        )
    listed = _read_manifest(root, field)
    folders = {str(p) for rel in listed for p in PurePosixPath(rel).parents if str(p) != "."}
    for rel, st in entries:
        if rel == MANIFEST:
            continue
        if stat.S_ISDIR(st.st_mode) and rel in folders:
            continue
        if not stat.S_ISREG(st.st_mode) or rel not in listed:
            raise _error(field, f"{str(root / rel)!r} was not written by fuzzy_l1; nothing written")
        if _digest((root / rel).read_bytes()) != listed[rel]:
            raise _error(
                field, f"{str(root / rel)!r} was changed since it was exported; nothing written"
            )
    return listed


def _safe_relative(rel: str) -> PurePosixPath:
    p = PurePosixPath(rel)
    if p.is_absolute() or ".." in p.parts or rel in ("", MANIFEST):
        raise ValueError(f"export file name {rel!r} is not a plain relative path")
    return p


def check_export(root: str | os.PathLike[str], field: str) -> Path:
    """Check, before any work, that an export may be written into the folder ``root``
    (see the module docstring); the typed error names ``field``. Returns the folder."""
    out = check_output_dir(root, lambda m: _error(field, m))
    if out.is_dir():
        _check_ours(out, field)
    return out


def write_export(root: str | os.PathLike[str], files: Mapping[str, bytes], field: str) -> Path:
    """Write ``files`` (relative POSIX path → content) into the folder ``root``, then the
    manifest; remove the earlier export's files that are not written again.

    ``field`` names the argument in errors (``"dir"``, ``"out"``). Everything is checked
    before anything is written: see the module docstring. Returns the folder.
    """
    out = check_output_dir(root, lambda m: _error(field, m))
    rels = {rel: _safe_relative(rel) for rel in files}
    previous = _check_ours(out, field) if out.is_dir() else {}
    out.mkdir(parents=True, exist_ok=True)
    for rel, data in files.items():
        target = out.joinpath(*rels[rel].parts)
        target.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(target, data)
    manifest = {
        "format": _FORMAT,
        "files": {rel: _digest(files[rel]) for rel in sorted(files)},
    }
    atomic_write(out / MANIFEST, (json.dumps(manifest, indent=1) + "\n").encode("utf-8"))
    for rel in sorted(set(previous) - set(files), reverse=True):
        (out / rel).unlink(missing_ok=True)
        _prune(out, PurePosixPath(rel).parent)
    return out


def _prune(root: Path, folder: PurePosixPath) -> None:
    """Remove ``folder`` and its parents below ``root`` while they are empty."""
    while str(folder) != ".":
        path = root.joinpath(*folder.parts)
        try:
            path.rmdir()
        except OSError:
            return
        folder = folder.parent
