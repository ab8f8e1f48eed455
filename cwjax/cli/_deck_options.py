"""Study decks on the command line: a deck's keys are the study command's option names
(underscored), so a deck becomes that command's defaults (`deck_defaults`), which explicit
flags then override (`--deck`), or the options of the same code path (`cwjax run`)."""

from __future__ import annotations

import argparse
import contextlib
import io

from . import _cwc, _paper, _risk, _sensitivity
from ._common import is_deprecated

#: Options about the console, not about the study: never deck keys.
CONSOLE_OPTIONS = frozenset({"quiet"})

#: Study command → the module that registers it.
STUDY_COMMANDS = {"paper": _paper, "risk": _risk, "sensitivity": _sensitivity, "cwc": _cwc}


def study_parser(kind: str) -> argparse.ArgumentParser:
    """The parser of study command `kind` on its own (`prog` "cwjax KIND")."""
    root = argparse.ArgumentParser(prog="cwjax")
    sub = root.add_subparsers(dest="command")
    STUDY_COMMANDS[kind].register(sub)
    return sub.choices[kind]


def option_actions(parser: argparse.ArgumentParser) -> dict[str, argparse.Action]:
    """`{deck key: action}`: every current `--long-option` as `long_option` (not the
    console's `CONSOLE_OPTIONS`)."""
    return {
        s[2:].replace("-", "_"): a
        for a in parser._actions
        if not is_deprecated(a)
        for s in a.option_strings
        if s.startswith("--") and s[2:].replace("-", "_") not in CONSOLE_OPTIONS
    }


def _as_parsed(action: argparse.Action, value):
    """A deck value as argparse would have parsed it (string options get strings)."""
    if value is None or isinstance(value, bool) or action.type is not None:
        return value
    if isinstance(value, list):
        return [str(v) for v in value]
    return str(value)


def deck_defaults(parser: argparse.ArgumentParser, deck) -> dict:
    """`{dest: value}` of the options study deck `deck` sets, for `parser.set_defaults`."""
    from ..deck import deck_options

    actions = option_actions(parser)
    return {actions[k].dest: _as_parsed(actions[k], v) for k, v in deck_options(deck).items()}


def apply_deck(parser: argparse.ArgumentParser, sub: argparse.ArgumentParser, argv, args):
    """`args` parsed again with `args.deck`'s values as the defaults of subcommand `sub`:
    the deck's values stand unless a flag was given (a deck of another kind is refused)."""
    from ..deck import read_deck

    deck = read_deck(args.deck, kind=args.command)
    sub.set_defaults(**deck_defaults(sub, deck))
    with contextlib.redirect_stderr(io.StringIO()):  # deprecation notes were shown once
        again, _ = parser.parse_known_args(argv)
    return again
