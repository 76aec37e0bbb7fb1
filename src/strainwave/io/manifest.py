"""``manifest.json``: every file of a results directory with its size and SHA-256.

The manifest also records the strainwave version and the input that produced the directory.
``created`` (UTC, ISO 8601) is the only field that differs between two runs on the same input;
set ``SOURCE_DATE_EPOCH`` (seconds since 1970, the reproducible-builds convention) to fix it.
Layout: ``docs/formats.md``.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
from pathlib import Path, PurePosixPath
from typing import Any

__all__ = [
    "MANIFEST_NAME",
    "FORMAT_VERSION",
    "sha256_file",
    "strainwave_version",
    "build_manifest",
    "write_manifest",
    "verify_manifest",
    "read_bundle_files",
]

MANIFEST_NAME = "manifest.json"
FORMAT_VERSION = 1


def sha256_file(path: Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with path.open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def strainwave_version() -> str:
    """The installed strainwave version (``strainwave.__version__``, else the package metadata)."""
    try:
        import strainwave

        v = getattr(strainwave, "__version__", None)
        if v:
            return str(v)
    except ImportError:  # pragma: no cover
        pass
    try:
        from importlib.metadata import version

        return version("strainwave")
    except Exception:  # noqa: BLE001 - not installed (running from a source tree)
        return "unknown"


def _timestamp() -> str:
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    now = (
        _dt.datetime.fromtimestamp(int(epoch), tz=_dt.UTC)
        if epoch
        else _dt.datetime.now(tz=_dt.UTC)
    )
    return now.replace(microsecond=0).isoformat().replace("+00:00", "Z")


def build_manifest(
    out_dir: Path,
    *,
    input_text: str,
    input_name: str | None = None,
    extra: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The manifest of every regular file under ``out_dir`` except the manifest itself.

    Paths are relative, with ``/`` separators, sorted.  ``"format": "strainwave-manifest"``
    is what marks a directory as a strainwave bundle (:mod:`strainwave.io.outdir`).

    Parameters
    ----------
    out_dir : Path
        The directory to list.
    input_text : str
        The design input exactly as read; its UTF-8 bytes are hashed.
    input_name : str, optional
        The design's name.
    extra : dict, optional
        More top-level fields.

    Returns
    -------
    dict
        The manifest, ready for :func:`json.dumps`.
    """
    files = []
    for p in sorted(out_dir.rglob("*"), key=lambda q: q.relative_to(out_dir).as_posix()):
        rel = p.relative_to(out_dir).as_posix()
        if not p.is_file() or rel == MANIFEST_NAME:
            continue
        files.append({"path": rel, "size": p.stat().st_size, "sha256": sha256_file(p)})
    data: dict[str, Any] = {
        "format": "strainwave-manifest",
        "format_version": FORMAT_VERSION,
        "strainwave_version": strainwave_version(),
        "created": _timestamp(),
        "input": {
            "name": input_name,
            "sha256": hashlib.sha256(input_text.encode("utf-8")).hexdigest(),
            "text": input_text,
        },
        "files": files,
    }
    if extra:
        data.update(extra)
    return data


def write_manifest(
    out_dir: Path,
    *,
    input_text: str,
    input_name: str | None = None,
    extra: dict[str, Any] | None = None,
) -> Path:
    """Write ``out_dir/manifest.json`` (call it last: it lists the files present).

    Parameters
    ----------
    out_dir : Path
        The directory to list and write into.
    input_text : str
        The design input exactly as read.
    input_name : str, optional
        The design's name.
    extra : dict, optional
        More top-level fields.

    Returns
    -------
    Path
        The manifest written.
    """
    data = build_manifest(out_dir, input_text=input_text, input_name=input_name, extra=extra)
    path = out_dir / MANIFEST_NAME
    path.write_text(
        json.dumps(data, indent=2, sort_keys=True, ensure_ascii=False) + "\n", encoding="utf-8"
    )
    return path


def verify_manifest(out_dir: Path) -> list[str]:
    """Differences between ``manifest.json`` and the files present (empty list: they agree).

    Parameters
    ----------
    out_dir : Path
        A directory holding a manifest.

    Returns
    -------
    list of str
        One line per difference: a file present but not listed (e.g. a user's file), listed
        but missing, or with another size or SHA-256.
    """
    data = json.loads((out_dir / MANIFEST_NAME).read_text(encoding="utf-8"))
    problems = []
    listed = {f["path"]: f for f in data["files"]}
    present = {p.relative_to(out_dir).as_posix() for p in out_dir.rglob("*") if p.is_file()}
    present.discard(MANIFEST_NAME)
    for rel in sorted(present - set(listed)):
        problems.append(f"{rel}: present but not in the manifest")
    for rel, f in sorted(listed.items()):
        p = out_dir / rel
        if not p.is_file():
            problems.append(f"{rel}: in the manifest but missing")
            continue
        if p.stat().st_size != f["size"]:
            problems.append(f"{rel}: size {p.stat().st_size} != {f['size']}")
        elif sha256_file(p) != f["sha256"]:
            problems.append(f"{rel}: SHA-256 differs")
    return problems


def _safe_rel(path: object) -> str | None:
    """``path`` as a normalised relative POSIX path inside the directory, else None."""
    if not isinstance(path, str) or not path or "\x00" in path or "\\" in path:
        return None
    p = PurePosixPath(path)
    if p.is_absolute() or any(part in ("", ".", "..") for part in path.split("/")):
        return None
    return p.as_posix()


def read_bundle_files(directory: Path) -> frozenset[str] | None:
    """The files of the strainwave bundle in ``directory``, or None if it holds none.

    Parameters
    ----------
    directory : Path
        A directory that may hold an earlier bundle.

    Returns
    -------
    frozenset of str or None
        The relative paths (``/`` separators) its ``manifest.json`` lists, plus
        ``manifest.json`` itself; None if there is no readable manifest whose ``format`` is
        ``"strainwave-manifest"``.  Entries that are not plain relative paths inside the
        directory (absolute, ``..``) are ignored: they are never touched.
    """
    path = Path(directory) / MANIFEST_NAME
    if path.is_symlink() or not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("format") != "strainwave-manifest":
        return None
    listed = {MANIFEST_NAME}
    entries = data.get("files")
    for entry in entries if isinstance(entries, list) else []:
        rel = _safe_rel(entry.get("path") if isinstance(entry, dict) else None)
        if rel is not None:
            listed.add(rel)
    return frozenset(listed)
