"""Keeping numba's on-disk cache honest when a kernel calls a kernel of another module.

The simulator's and the control cycle's kernels are ``@numba.njit(cache=True)``: the first run on a
machine compiles them and writes the machine code beside each module (``__pycache__/*.nbi``,
``*.nbc``); later runs load it. numba invalidates a cached kernel when *its own* source file
changes, but a kernel that calls one from another module (the plate's sub-step calls the
relaxation's sweep, the sweep's caller is compiled with the sweep inlined) keeps the callee's old
code after only the callee's file changed: a stale cache would silently run yesterday's physics.

So on import the package hashes the source of every module that uses numba and compares the digest
with the one stored beside the cache; when they differ it deletes the package's cache files, and
every kernel compiles afresh once. An installed, read-only package has nothing to check (its
sources do not change) and is left alone.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_STAMP = Path("__pycache__") / "numba_sources.sha256"  # in the package folder


def kernel_sources(package: Path = _PACKAGE) -> list[Path]:
    """The package's modules that compile with numba, in a stable order."""
    return sorted(p for p in package.rglob("*.py") if "numba" in p.read_text(encoding="utf-8"))


def sources_digest(paths: list[Path], package: Path = _PACKAGE) -> str:
    """SHA-256 over the modules' paths (relative to ``package``) and contents."""
    digest = hashlib.sha256()
    for path in paths:
        digest.update(str(path.relative_to(package)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def cache_files(package: Path = _PACKAGE) -> list[Path]:
    """numba's cache files (index and data) beside the package's modules."""
    return [p for pattern in ("*.nbi", "*.nbc") for p in package.rglob(f"__pycache__/{pattern}")]


def ensure_fresh(package: Path = _PACKAGE) -> bool:
    """Delete the package's numba cache if any kernel module changed since it was written;
    whether it did. Does nothing where the package folder is not writable."""
    if not os.access(package, os.W_OK):
        return False
    digest = sources_digest(kernel_sources(package), package)
    stamp = package / _STAMP
    try:
        if stamp.read_text() == digest:
            return False
    except OSError:
        pass
    for path in cache_files(package):
        path.unlink(missing_ok=True)
    try:
        stamp.parent.mkdir(exist_ok=True)
        tmp = stamp.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(digest)
        tmp.replace(stamp)  # atomic: parallel workers may race here
    except OSError:
        return True
    return True
