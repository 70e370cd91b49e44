"""Files read and written by the library: bounded reads of regular files only, output
paths checked before any work, atomic replacement of files that are the library's own.

Reads open the file without blocking (a FIFO does not hang the caller), refuse anything
that is not a regular file (``/dev/zero``, a FIFO, a folder) and anything over its size
limit, before reading a byte. Writes go to a temporary file in the target's folder, are
flushed and fsynced, then renamed over the target, so a crash leaves the old file or the
new one, never a part. A target that exists must be a regular file (not a link, folder
or device) that the caller recognises as its own; anything else is refused untouched.
"""

from __future__ import annotations

import json
import os
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ._limits import MAX_NESTING
from .errors import FuzzyL1Error

__all__ = [
    "ErrorFactory",
    "atomic_write",
    "check_nesting",
    "check_output_dir",
    "check_output_file",
    "head_bytes",
    "read_json",
    "read_limited",
]

#: Builds the typed error for a message (each caller picks its class and field).
ErrorFactory = Callable[[str], FuzzyL1Error]

_OPEN_FLAGS = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)


def _open_regular(path: str | os.PathLike[str], error: ErrorFactory) -> tuple[int, int]:
    """``(fd, size)`` of a regular file opened for reading, or the typed error."""
    name = os.fspath(path)
    try:
        fd = os.open(name, _OPEN_FLAGS | getattr(os, "O_BINARY", 0))
    except OSError as exc:
        raise error(f"cannot read {name!r}: {exc.strerror or exc}") from None
    try:
        st = os.fstat(fd)
    except OSError as exc:
        os.close(fd)
        raise error(f"cannot read {name!r}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(st.st_mode):
        os.close(fd)
        raise error(f"{name!r} is not a regular file")
    return fd, st.st_size


def read_limited(path: str | os.PathLike[str], limit: int, error: ErrorFactory) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them; a longer file,
    one that grows past the limit while read, or a non-regular one is the typed error."""
    fd, size = _open_regular(path, error)
    name = os.fspath(path)
    try:
        if size > limit:
            raise error(f"{name!r} has {size} bytes, over the limit of {limit} bytes")
        chunks: list[bytes] = []
        total = 0
        while total <= limit:
            chunk = os.read(fd, min(1 << 20, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    except OSError as exc:
        raise error(f"cannot read {name!r}: {exc.strerror or exc}") from None
    finally:
        os.close(fd)
    if total > limit:
        raise error(f"{name!r} is over the limit of {limit} bytes")
    return b"".join(chunks)


def head_bytes(path: str | os.PathLike[str], n: int) -> bytes | None:
    """The first ``n`` bytes of a regular file, or ``None`` if it cannot be read as one."""
    try:
        fd, _ = _open_regular(path, _Unreadable)
    except _Unreadable:
        return None
    try:
        return os.read(fd, n)
    except OSError:
        return None
    finally:
        os.close(fd)


class _Unreadable(FuzzyL1Error):
    """Internal: a file :func:`head_bytes` cannot read (never escapes)."""


def check_nesting(obj: Any, error: ErrorFactory, limit: int = MAX_NESTING) -> None:
    """Refuse a parsed document whose lists and dicts nest deeper than ``limit``
    (iteratively: no recursion however deep it is)."""
    stack: list[tuple[Any, int]] = [(obj, 1)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, dict):
            children: Any = item.values()
        elif isinstance(item, list):
            children = item
        else:
            continue
        if depth > limit:
            raise error(f"nested deeper than the limit of {limit} levels")
        stack.extend((c, depth + 1) for c in children if isinstance(c, (dict, list)))


def read_json(path: str | os.PathLike[str], limit: int, error: ErrorFactory) -> Any:
    """A JSON document from a regular file of at most ``limit`` bytes, nested at most
    :data:`~fuzzy_l1._limits.MAX_NESTING` deep; every failure is the typed error."""
    name = os.fspath(path)
    data = read_limited(path, limit, error)
    try:
        doc = json.loads(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise error(f"{name!r} is not UTF-8 text: {exc}") from None
    except RecursionError:
        raise error(f"{name!r}: nested deeper than the limit of {MAX_NESTING} levels") from None
    except ValueError as exc:
        raise error(f"{name!r} is not valid JSON: {exc}") from None
    check_nesting(doc, lambda m: error(f"{name!r}: {m}"))
    return doc


def _parent(p: Path) -> Path:
    return p.parent if str(p.parent) else Path(".")


def check_output_file(
    path: str | os.PathLike[str],
    error: ErrorFactory,
    is_ours: Callable[[Path], bool] | None = None,
    what: str = "file written by fuzzy_l1",
) -> Path:
    """Check, before any work, that ``path`` can be written and replaced safely.

    Its folder must exist, be a folder and be writable. If ``path`` exists it must be a
    regular file (a symbolic link is refused even when it points to one: replacing it
    would cut the link, writing through it would touch a file elsewhere) for which
    ``is_ours`` is true. Returns the path.
    """
    p = Path(path)
    parent = _parent(p)
    if not parent.is_dir():
        raise error(f"cannot write {str(p)!r}: folder {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise error(f"cannot write {str(p)!r}: folder {str(parent)!r} is not writable")
    try:
        st = os.lstat(p)
    except FileNotFoundError:
        return p
    except OSError as exc:
        raise error(f"cannot write {str(p)!r}: {exc.strerror or exc}") from None
    if stat.S_ISLNK(st.st_mode):
        raise error(f"{str(p)!r} is a symbolic link; refusing to replace it")
    if stat.S_ISDIR(st.st_mode):
        raise error(f"{str(p)!r} is a folder, not a file")
    if not stat.S_ISREG(st.st_mode):
        raise error(f"{str(p)!r} is not a regular file; refusing to replace it")
    if is_ours is not None and not is_ours(p):
        raise error(f"{str(p)!r} exists and is not a {what}; refusing to overwrite it")
    return p


def check_output_dir(path: str | os.PathLike[str], error: ErrorFactory) -> Path:
    """Check, before any work, that the folder ``path`` exists or can be created: an
    existing path must be a folder (not a file), else its nearest existing ancestor must
    be a writable folder. Returns the path."""
    p = Path(path)
    if p.exists() or p.is_symlink():
        if not p.is_dir():
            raise error(f"{str(p)!r} exists and is not a folder")
        if not os.access(p, os.W_OK | os.X_OK):
            raise error(f"folder {str(p)!r} is not writable")
        return p
    ancestor = _parent(p)
    while not (ancestor.exists() or ancestor.is_symlink()) and ancestor != _parent(ancestor):
        ancestor = _parent(ancestor)
    if not ancestor.is_dir():
        raise error(f"cannot create folder {str(p)!r}: {str(ancestor)!r} is not a folder")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise error(f"cannot create folder {str(p)!r}: {str(ancestor)!r} is not writable")
    return p


def atomic_write(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary file, fsync, rename, fsync of
    the folder). On any failure, Ctrl-C included, the temporary file is removed and the
    old file is intact."""
    target = Path(path)
    directory = _parent(target)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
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
