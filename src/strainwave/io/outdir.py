"""The output directory of a run: checked before any computation, switched atomically.

Rules (``docs/formats.md``, "The output directory"):

* a directory that does not exist is created (its parent must exist and be writable);
* a directory holding an earlier strainwave bundle (a ``manifest.json`` whose ``format`` is
  ``"strainwave-manifest"``) is updated: the files that manifest lists are replaced or, if the
  new run does not produce them, removed; files it does not list are never touched;
* a non-empty directory without such a manifest is refused, unless ``force`` is given; then
  only the files strainwave writes are written and nothing else is touched or removed.

A run writes into a temporary sibling directory (``.NAME.strainwave-tmp-XXXX``, returned by
:meth:`OutputDir.open`) and :meth:`OutputDir.commit` switches it in: one :func:`os.rename` if
the directory is new, else the old bundle's files are moved into a sibling backup directory,
the new files moved in and the backup removed; any failure on the way restores the complete
old bundle.  The temporary and backup directories never outlive the run (``with OutputDir``).

:func:`handle_signals` turns SIGINT, SIGTERM and SIGHUP into :class:`Interrupted`; inside
:func:`critical` (the switch, the clean-up) a signal is held back until the block has finished,
so that an interrupted run leaves the complete old or the complete new bundle, never a mix.

No command-line words here: the CLI adds ``--out`` / ``--force`` to the messages.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path, PurePosixPath
from types import TracebackType

from ..errors import StrainwaveError
from .manifest import MANIFEST_NAME, read_bundle_files
from .signals import Interrupted, critical, handle_signals

__all__ = [
    "OutDirError",
    "NonEmptyError",
    "UnlistedFileError",
    "SwitchError",
    "Interrupted",
    "OutputDir",
    "prepare_output",
    "read_bundle_files",
    "handle_signals",
    "critical",
    "TMP_TAG",
    "BACKUP_TAG",
]

#: Part of the name of the temporary directory a run writes into.
TMP_TAG = ".strainwave-tmp-"
#: Part of the name of the directory the old bundle is moved into during the switch.
BACKUP_TAG = ".strainwave-backup-"


class OutDirError(StrainwaveError):
    """The output directory cannot be used; raised before anything in it was changed.

    :attr:`forceable` says whether ``force`` would have accepted it.
    """

    forceable = False


class NonEmptyError(OutDirError):
    """The directory is not empty and holds no strainwave bundle (``force`` overrides)."""

    forceable = True


class UnlistedFileError(OutDirError):
    """A new file would replace one the old manifest does not list (``force`` overrides)."""

    forceable = True


class SwitchError(StrainwaveError):
    """Moving the new bundle into place failed; the old bundle was restored (or kept aside)."""


# --- the output directory -------------------------------------------------------------------


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _files_under(root: Path) -> list[str]:
    """Relative POSIX paths of the regular files under ``root``, ``manifest.json`` last."""
    rels = [
        p.relative_to(root).as_posix()
        for p in root.rglob("*")
        if p.is_file() and not p.is_symlink()
    ]
    return sorted(rels, key=lambda r: (r == MANIFEST_NAME, r))


def _make_dirs(root: Path, rel_dir: PurePosixPath) -> list[Path]:
    """Create the missing directories of ``rel_dir`` under ``root``; the ones created."""
    made: list[Path] = []
    cur = root
    for part in rel_dir.parts:
        cur = cur / part
        if not os.path.lexists(cur):
            os.mkdir(cur)
            made.append(cur)
    return made


class OutputDir:
    """The output directory of one run; see the module docstring for the rules.

    Use :func:`prepare_output` (checks only), then ``with out:`` (creates the temporary
    directory :attr:`tmp`), write every file of the new bundle into :attr:`tmp`, and call
    :meth:`commit`.  Leaving the ``with`` block removes whatever is left of :attr:`tmp`.

    Parameters
    ----------
    path : str or Path
        The directory the user named.
    force : bool
        Accept a non-empty directory that holds no strainwave manifest.

    Raises
    ------
    OutDirError
        The directory cannot be used (a file, a missing parent, not writable, non-empty
        without a manifest and no ``force``).
    """

    def __init__(self, path: str | os.PathLike[str], *, force: bool = False) -> None:
        given = os.fspath(path)
        if not given:
            raise OutDirError("empty directory name")
        self.given = given
        self.force = force
        absolute = Path(os.path.abspath(given))
        if os.path.lexists(absolute) and not absolute.exists():
            raise OutDirError(f"{given!r} is a broken symbolic link")
        self.exists = absolute.exists()
        self.old_files: frozenset[str] = frozenset()
        self.has_bundle = False
        if self.exists:
            if not absolute.is_dir():
                raise OutDirError(f"{given!r} exists and is not a directory")
            self.path = Path(os.path.realpath(absolute))
            if not os.access(self.path, os.W_OK | os.X_OK):
                raise OutDirError(f"{given!r} is not writable")
            old = read_bundle_files(self.path)
            if old is not None:
                self.old_files, self.has_bundle = old, True
            else:
                try:
                    with os.scandir(self.path) as it:
                        non_empty = any(True for _ in it)
                except OSError as exc:
                    raise OutDirError(f"cannot read {given!r}: {exc.strerror}") from None
                if non_empty and not force:
                    what = (
                        "a manifest.json that is not a strainwave manifest"
                        if os.path.lexists(self.path / MANIFEST_NAME)
                        else "no strainwave manifest.json"
                    )
                    raise NonEmptyError(
                        f"{given!r} is not empty and holds {what}; strainwave will not write "
                        "into it (choose a new or empty directory)"
                    )
        else:
            parent = absolute.parent
            if not parent.is_dir():
                reason = "does not exist" if not os.path.lexists(parent) else "is not a directory"
                raise OutDirError(f"cannot create {given!r}: its parent {str(parent)!r} {reason}")
            self.path = Path(os.path.realpath(parent)) / absolute.name
            if not os.access(parent, os.W_OK | os.X_OK):
                raise OutDirError(f"cannot create {given!r}: {str(parent)!r} is not writable")
        self.tmp: Path | None = None
        self._backup: Path | None = None
        self.kept_backup: Path | None = None
        self.committed = False

    # -- temporary directory --

    def _sibling(self, tag: str) -> Path:
        """A new private directory for ``tag`` on the file system of :attr:`path`."""
        name = self.path.name or "out"
        prefix = f".{name}{tag}"
        parent = self.path.parent
        inside = self.exists and (
            not os.access(parent, os.W_OK | os.X_OK)
            or os.stat(parent).st_dev != os.stat(self.path).st_dev
        )
        if not inside:
            try:
                return Path(tempfile.mkdtemp(prefix=prefix, dir=parent))
            except OSError:
                if not self.exists:
                    raise
        # the parent is unusable (read-only, another file system): inside the directory
        return Path(tempfile.mkdtemp(prefix=prefix, dir=self.path))

    def open(self) -> Path:
        """Create the temporary directory the run writes into; return it.

        Raises
        ------
        OutDirError
            The location is not writable (read-only file system, permissions).
        """
        with critical():
            if self.tmp is None:
                try:
                    self.tmp = self._sibling(TMP_TAG)
                except OSError as exc:
                    what = "write into" if self.exists else "create"
                    raise OutDirError(
                        f"cannot {what} {self.given!r}: {exc.strerror or exc}"
                    ) from None
                os.chmod(self.tmp, 0o777 & ~_umask())
        return self.tmp

    def cleanup(self) -> None:
        """Remove the temporary directory (and a backup no longer needed), if any."""
        with critical():
            if self.tmp is not None:
                shutil.rmtree(self.tmp, ignore_errors=True)
                self.tmp = None
            if self._backup is not None and self.kept_backup is None:
                shutil.rmtree(self._backup, ignore_errors=True)
                self._backup = None

    def __enter__(self) -> OutputDir:
        self.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.cleanup()

    # -- the switch --

    def commit(self) -> list[str]:
        """Switch the finished temporary directory in as the new bundle.

        Returns
        -------
        list of str
            The relative paths of the files of the new bundle.

        Raises
        ------
        OutDirError
            A file of the new bundle would overwrite a file the old manifest does not list (and
            ``force`` was not given), or a file or directory is in the way; nothing changed.
        SwitchError
            A move failed; the old bundle was put back (the message says where it was kept
            if even that failed).
        """
        if self.tmp is None:
            raise RuntimeError("OutputDir.commit() before open()")
        with critical():
            new = _files_under(self.tmp)
            if not self.exists:
                self._rename_new()
            else:
                self._switch(new)
            self.committed = True
            self.cleanup()
        return new

    def _rename_new(self) -> None:
        assert self.tmp is not None
        try:
            os.rename(self.tmp, self.path)
        except OSError as exc:
            raise SwitchError(
                f"cannot create {self.given!r}: {exc.strerror or exc}; nothing was written"
            ) from None
        self.tmp = None

    def _check_in_the_way(self, new: list[str]) -> None:
        for rel in new:
            pure = PurePosixPath(rel)
            cur = self.path
            for part in pure.parent.parts:
                cur = cur / part
                if os.path.lexists(cur) and (cur.is_symlink() or not cur.is_dir()):
                    raise OutDirError(
                        f"{str(cur)!r} is in the way of {rel} (not a directory); nothing "
                        "was changed"
                    )
            dest = self.path / rel
            if not os.path.lexists(dest):
                continue
            if dest.is_dir() and not dest.is_symlink():
                raise OutDirError(
                    f"{str(dest)!r} is a directory where strainwave writes a file; nothing "
                    "was changed"
                )
            if rel not in self.old_files and not self.force:
                raise UnlistedFileError(
                    f"{str(dest)!r} is not listed in the old manifest.json, so strainwave "
                    "will not overwrite it (move it away); nothing was changed"
                )

    def _ours(self, rel: str) -> bool:
        """Whether the old bundle's ``rel`` is a file we may move (no symlinked directory)."""
        cur = self.path
        parts = PurePosixPath(rel).parts
        for part in parts[:-1]:
            cur = cur / part
            if cur.is_symlink() or not cur.is_dir():
                return False
        dest = cur / parts[-1]
        return os.path.lexists(dest) and (dest.is_symlink() or not dest.is_dir())

    def _switch(self, new: list[str]) -> None:
        assert self.tmp is not None
        self._check_in_the_way(new)
        # the old bundle's files, and (with force) the unlisted files we replace
        move_out = sorted(r for r in self.old_files | set(new) if self._ours(r))
        stale = [r for r in move_out if r not in set(new)]
        try:
            backup = self._backup = self._sibling(BACKUP_TAG)
        except OSError as exc:
            raise SwitchError(
                f"cannot create a backup directory next to {self.given!r}: "
                f"{exc.strerror or exc}; nothing changed"
            ) from None
        moved: list[str] = []
        placed: list[Path] = []
        made: list[Path] = []
        try:
            for rel in move_out:
                _make_dirs(backup, PurePosixPath(rel).parent)
                os.replace(self.path / rel, backup / rel)
                moved.append(rel)
            for rel in new:
                made += _make_dirs(self.path, PurePosixPath(rel).parent)
                os.replace(self.tmp / rel, self.path / rel)
                placed.append(self.path / rel)
        except Exception as exc:
            problems = self._roll_back(backup, moved, placed, made)
            if problems:
                self.kept_backup = backup
                raise SwitchError(
                    f"moving the new files into {self.given!r} failed ({exc}) and so did "
                    f"putting the old ones back ({problems[0]}); the old files are kept in "
                    f"{str(backup)!r}"
                ) from exc
            raise SwitchError(
                f"moving the new files into {self.given!r} failed ({exc}); the old files "
                "were put back, nothing changed"
            ) from exc
        # the directories that held only removed files of the old bundle
        for rel in stale:
            d = (self.path / rel).parent
            while d != self.path:
                try:
                    os.rmdir(d)
                except OSError:
                    break
                d = d.parent

    def _roll_back(
        self, backup: Path, moved: list[str], placed: list[Path], made: list[Path]
    ) -> list[str]:
        problems: list[str] = []
        for p in reversed(placed):
            try:
                p.unlink()
            except OSError as exc:
                problems.append(f"{p}: {exc}")
        for d in reversed(made):
            with contextlib.suppress(OSError):
                os.rmdir(d)
        for rel in reversed(moved):
            try:
                _make_dirs(self.path, PurePosixPath(rel).parent)
                os.replace(backup / rel, self.path / rel)
            except OSError as exc:
                problems.append(f"{rel}: {exc}")
        return problems


def prepare_output(path: str | os.PathLike[str], *, force: bool = False) -> OutputDir:
    """Check the output directory ``path`` before any computation.

    Parameters
    ----------
    path : str or Path
        The directory the user named.
    force : bool
        Accept a non-empty directory without a strainwave manifest.

    Returns
    -------
    OutputDir
        Not yet opened: use it as ``with out: ... out.commit()``.

    Raises
    ------
    OutDirError
        The directory cannot be used; nothing was created or changed.
    """
    return OutputDir(path, force=force)
