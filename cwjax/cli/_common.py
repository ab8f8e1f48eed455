"""What every subcommand shares: the help formatter (defaults shown), the `--out` check and
the staged output folder (a command's files appear together or not at all), progress lines.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Iterable
from pathlib import Path

#: Free space a command needs in the `--out` file system before it starts [bytes]: the
#: largest default output set (the paper study with figures) is about 15 MB.
MIN_FREE_BYTES = 50 * 1024**2


class HelpFormatter(argparse.HelpFormatter):
    """argparse's formatter with `(default: …)` after every option that has a value,
    lists written as on the command line (space-separated); flags (store_true) and options
    whose help already says what their default is are left alone."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if (
            not action.option_strings
            or action.nargs == 0
            or default is None
            or default is argparse.SUPPRESS
            or "default" in text.lower()
        ):
            return text
        if isinstance(default, list | tuple):
            shown = " ".join(_fmt(v) for v in default)
        else:
            shown = _fmt(default)
        shown = shown.replace("%", "%%")
        return f"{text} (default: {shown})" if text else f"(default: {shown})"


def _fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def progress(msg: str) -> None:
    """A time-stamped progress line on stderr (the heartbeat of the long commands)."""
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def check_twist_ratio(flag: str, value: float, *, zero_ok: bool = False) -> None:
    """A twist 1:N from the command line: finite N ≥ 10 (as `cwjax.track.twist_faults`),
    or 0 for no faults where the command allows it."""
    if zero_ok and value == 0:
        return
    if not (math.isfinite(value) and value >= 10.0):
        none = "0 (no faults) or " if zero_ok else ""
        raise ValueError(f"{flag} = {value:g}; allowed: {none}N ≥ 10 (a twist of 1:N)")


def _nearest_existing(path: Path) -> Path:
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class OutputFolder:
    """The output folder `--out` of one command, staged.

    Created before any computing: it checks the value (a file there, a file above it, a
    folder that cannot be created or written, too little free space: `ValueError` naming
    the flag and the value) and makes a temporary folder next to the target on the same file
    system (`dir`). The command writes all its files into `dir`; `commit()` moves them into
    the target at the end — a missing target is renamed into place in one step, an existing
    one receives the files one rename each, and a rename that fails puts back what was
    there. Files already in the target that the command does not write are never touched.
    Leaving the `with` block by an exception removes `dir` (nothing new anywhere), unless
    `keep_partial` is set and the command had saved something (the paper and risk
    checkpoints): then `dir` stays and a line on stderr says where.
    """

    def __init__(
        self,
        value: str | os.PathLike,
        *,
        flag: str = "--out",
        keep_partial: bool = False,
        min_free_bytes: int = MIN_FREE_BYTES,
    ) -> None:
        self.flag = flag
        self.keep_partial = keep_partial
        text = os.fspath(value)
        if not text.strip():
            raise ValueError(f"{flag} = {text!r}; allowed: a folder path (existing or new)")
        self.target = Path(os.path.abspath(os.path.expanduser(text)))
        self._value = text
        if self.target.exists() and not self.target.is_dir():
            raise ValueError(
                f"{flag} = {text!r} is an existing file; allowed: a folder (existing or new)"
            )
        # stage on the file system the target really lives on (a symlink in the path may
        # lead elsewhere), so that the final renames cannot fail with EXDEV
        real = Path(os.path.realpath(self.target))
        anchor = _nearest_existing(real.parent)
        if not anchor.is_dir():
            raise ValueError(
                f"{flag} = {text!r} cannot be created: {str(anchor)!r} is a file, not a folder"
            )
        self.dir = self._make_stage(anchor, real)
        try:
            free = shutil.disk_usage(self.dir).free
        except OSError:
            free = None
        if free is not None and free < min_free_bytes:
            self.discard()
            raise ValueError(
                f"{flag} = {text!r}: {free / 1e6:.1f} MB free there; allowed: a file system "
                f"with at least {min_free_bytes / 1e6:.0f} MB free"
            )
        self.committed: list[Path] = []

    def _make_stage(self, anchor: Path, real: Path) -> Path:
        prefix = f".{self.target.name or 'out'}.cwjax-tmp-"
        places = [anchor]
        if real.is_dir():  # parent not writable (`--out ~`): stage inside the target
            places.append(real)
        errors = []
        for place in places:
            try:
                return Path(tempfile.mkdtemp(prefix=prefix, dir=place))
            except OSError as err:
                errors.append(err)
        err = errors[-1]
        what = "written" if self.target.is_dir() else "created"
        raise ValueError(
            f"{self.flag} = {self._value!r} cannot be {what}: "
            f"{err.strerror or err} ({str(Path(err.filename or places[-1]))!r})"
        )

    # -- the command's side ------------------------------------------------------------

    def __truediv__(self, name: str) -> Path:
        """Path of an output file inside the staging folder (`stage / "tables.csv"`)."""
        return self.dir / name

    def __enter__(self) -> OutputFolder:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            if self.dir.exists():  # commit() not called: nothing to keep
                self.discard()
            return
        if self.keep_partial and self.dir.exists() and any(self.dir.iterdir()):
            print(
                f"partial results kept in {self.dir} ({self.target} left unchanged)",
                file=sys.stderr,
            )
        else:
            self.discard()

    def discard(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)

    def commit(self, written: Iterable[os.PathLike] = ()) -> list[Path]:
        """Move every staged file into the target; return the final paths, those of
        `written` first in that order, then any other staged file by name."""
        files = sorted(p for p in self.dir.rglob("*") if p.is_file())
        order = {Path(p): i for i, p in enumerate(written)}
        files.sort(key=lambda p: (order.get(p, len(order)), str(p)))
        rel = [p.relative_to(self.dir) for p in files]
        self.target.parent.mkdir(parents=True, exist_ok=True)
        moved_whole = False
        if not os.path.lexists(self.target):
            os.chmod(self.dir, 0o777 & ~_umask())
            try:
                os.rename(self.dir, self.target)  # one step: all files or none
                moved_whole = True
            except OSError:  # appeared meanwhile, or another file system: file by file
                os.chmod(self.dir, 0o700)
        if not moved_whole:
            self._move_files(rel)
            self.discard()
        self.committed = [self.target / r for r in rel]
        return list(self.committed)

    def _move_files(self, rel: list[Path]) -> None:
        backup = Path(tempfile.mkdtemp(prefix=".cwjax-backup-", dir=self.dir))
        done: list[tuple[Path, Path | None]] = []  # (destination, its old file)
        try:
            for i, r in enumerate(rel):
                dest = self.target / r
                dest.parent.mkdir(parents=True, exist_ok=True)
                old = None
                if dest.exists():
                    old = backup / str(i)
                    os.replace(dest, old)
                done.append((dest, old))
                os.replace(self.dir / r, dest)
        except BaseException:
            for dest, old in reversed(done):  # put back what was there
                with contextlib.suppress(OSError):
                    if old is not None:
                        os.replace(old, dest)
                    elif dest.exists():
                        dest.unlink()
            raise
