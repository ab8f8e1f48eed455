"""What every subcommand shares: the help formatter (defaults shown), the `--out` option
(default `cwjax-out/<command>`), its check and the staged output folder (a command's files
appear together or not at all), space-separated lists, deprecated spellings, progress lines.

One spelling per quantity across the commands, the unit in the name (`--mean-wind-m-s`,
`--twist-ratio`, `--no-figures`); `--seed S` is one (first) seed, `--seeds S …` a list of
seeds, `--samples N` a number of realisations. Old spellings stay accepted, hidden from the
help, with a one-line note on stderr (`add_deprecated_alias`).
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


#: Root of the default output folders: command `name` writes into `cwjax-out/<name>`.
DEFAULT_OUT_ROOT = "cwjax-out"


def add_out_argument(parser: argparse.ArgumentParser, command: str) -> None:
    """`--out DIR`, default `cwjax-out/<command>` (each command its own folder)."""
    parser.add_argument(
        "--out", default=f"{DEFAULT_OUT_ROOT}/{command}", metavar="DIR", help="output folder"
    )


def add_deck_argument(parser: argparse.ArgumentParser, command: str) -> None:
    """`--deck FILE`: a TOML deck of this command (`cwjax init <command>`) whose values are
    the defaults; flags given on the command line win (docs/decks.md)."""
    parser.add_argument(
        "--deck",
        default=None,
        metavar="FILE",
        help=f"TOML deck (cwjax init {command}): its values are the defaults, flags given "
        "here win (default: none)",
    )


def deck_copy(args: argparse.Namespace, folder: Path) -> list[Path]:
    """`[folder/deck.toml]`, a copy of the `--deck` file as given (the options in effect,
    flags included, are in the command's own outputs), or `[]` when no deck was given."""
    if getattr(args, "deck", None) is None:
        return []
    from ..io import write_text

    return [write_text(folder / "deck.toml", Path(args.deck).read_text(encoding="utf-8"))]


class _DeprecatedAlias(argparse.Action):
    """An old spelling of an option: a one-line note on stderr, then exactly what the
    current spelling does (the current option's own action is called)."""

    def __init__(self, option_strings, dest, *, target: argparse.Action, **kwargs) -> None:
        super().__init__(option_strings, dest, **kwargs)
        self.target = target

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        new = self.target.option_strings[0]
        print(
            f"{parser.prog}: note: {option_string} is deprecated, use {new} (same meaning)",
            file=sys.stderr,
        )
        self.target(parser, namespace, values, new)


def add_deprecated_alias(parser: argparse.ArgumentParser, old: str, new: str) -> None:
    """Keep `old` working as a hidden spelling of the option `new` (already added): same
    value syntax and destination, not listed in `--help`, a deprecation note when used."""
    target = parser._option_string_actions[new]
    parser.add_argument(
        old,
        action=_DeprecatedAlias,
        target=target,
        dest=target.dest,
        nargs=target.nargs,
        const=target.const,
        type=target.type,
        choices=target.choices,
        metavar=target.metavar,
        default=argparse.SUPPRESS,  # the current spelling's default stands
        help=argparse.SUPPRESS,
    )


def is_deprecated(action: argparse.Action) -> bool:
    return isinstance(action, _DeprecatedAlias)


class _Flatten(argparse.Action):
    """`nargs="+"` of a `list_of` type: every item is a list (comma form), joined."""

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        setattr(namespace, self.dest, [x for item in values for x in item])


def list_of(kind: type, what: str, example: str):
    """argparse `type` for one item of a space-separated list; an item may itself be a
    comma-separated list (the older form, `10,15,20`), so both spellings give the same.
    argparse names the flag in front of the message."""
    noun = "an integer" if kind is int else "a number"

    def convert(text: str) -> list:
        parts = [t.strip() for t in text.split(",") if t.strip()]
        try:
            values = [kind(t) for t in parts]
        except ValueError:
            values = None
        if not values:
            raise argparse.ArgumentTypeError(
                f"{text!r} is not {noun}; allowed: {what}, space-separated, e.g. {example}"
            )
        return values

    convert.__name__ = f"list of {kind.__name__}"
    return convert


def add_list_argument(
    parser: argparse.ArgumentParser,
    flag: str,
    *,
    kind: type = float,
    what: str,
    example: str,
    default,
    help: str,
    metavar: str | None = None,
) -> None:
    """A list option, `nargs="+"`: `FLAG 10 15 20` (also `FLAG 10,15,20`) → [10.0, 15.0, 20.0]."""
    parser.add_argument(
        flag,
        nargs="+",
        type=list_of(kind, what, example),
        action=_Flatten,
        default=list(default),
        metavar=metavar,
        help=help,
    )


def add_seeds_argument(parser: argparse.ArgumentParser, help: str) -> None:
    """`--seeds S …`: a list of turbulence seeds, default `0` (`--seed S` is one seed)."""
    add_list_argument(
        parser,
        "--seeds",
        kind=int,
        what="integer seeds ≥ 0",
        example="0 1 2",
        default=[0],
        metavar="S",
        help=help,
    )


def add_vehicle_argument(parser: argparse.ArgumentParser, note: str = "") -> None:
    """`--vehicle PRESET`: a preset of `cwjax.vehicle.PRESETS`, default `class365_like`;
    `note` adds what the command does with it."""
    from ..vehicle import PRESETS

    parser.add_argument(
        "--vehicle",
        choices=sorted(PRESETS),
        default="class365_like",
        help="vehicle preset (docs/vehicle.md): class365_like (the paper study's), "
        "class365_public (a Class 365 from public data, with yaw dampers), manchester_vehicle1"
        + note,
    )


def add_solver_argument(parser: argparse.ArgumentParser) -> None:
    """`--solver tsit5|bosh3` of the paper and risk commands (`cwjax.pipeline.STUDY_SOLVERS`)."""
    from ..pipeline import STUDY_SOLVERS

    parser.add_argument(
        "--solver",
        choices=tuple(STUDY_SOLVERS),
        default="tsit5",
        help=(
            "integrator: 'tsit5' (Tsit5 at rtol 1e-6) or 'bosh3' (Bogacki-Shampine 3(2) at "
            "rtol 1e-5: about 1.3x faster, every peak of the seed-0 paper matrix within 3e-4, "
            "but off by up to 0.09 in Y/Q on runs where a wheel lifts): docs/performance.md "
            "section 9 (default: tsit5)"
        ),
    )


def add_formulation_argument(parser: argparse.ArgumentParser) -> None:
    """`--formulation reference|condensed` of the vehicle model (`SimulationConfig`)."""
    parser.add_argument(
        "--formulation",
        choices=("reference", "condensed"),
        default="reference",
        help=(
            "vehicle formulation: 'reference' (every wheelset coordinate dynamic on the Hertz "
            "contact) or 'condensed' (wheelset vertical/roll quasi-static on the contact, "
            "about 3x faster; at 100 mph its peaks differ from the reference's by up to 0.03 "
            "(0.13 near hunting): docs/performance.md §8)"
        ),
    )


def add_no_figures_argument(parser: argparse.ArgumentParser, what: str = "the PNG figures"):
    """`--no-figures`: data files only (the figures are not drawn)."""
    parser.add_argument("--no-figures", action="store_true", help=f"skip {what}")


def figure_saver(args: argparse.Namespace):
    """`save(path, draw, *draw_args)`: the figure `draw(*draw_args)` saved to `path`, as a
    list of that one path, or `[]` without drawing it when `--no-figures` was given."""

    def save(path, draw, *draw_args) -> list:
        if getattr(args, "no_figures", False):
            return []
        from ..plot import save_figure

        return [save_figure(draw(*draw_args), path)]

    return save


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
