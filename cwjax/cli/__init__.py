"""The `cwjax` command: parses arguments, converts units at the edge, calls library code.

Each subcommand lives in its own module `cwjax/cli/_<name>.py` exposing
`register(subparsers)`; the module adds its parser and sets `func` to a callable taking the
parsed namespace and returning an exit code.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .._version import __version__

# Subcommand modules, in the order `--help` lists them.
COMMANDS: list[str] = [
    "paper",
    "risk",
    "sensitivity",
    "cwc",
    "wind",
    "loads",
    "track",
    "contact",
]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cwjax",
        description="Differentiable railway-vehicle cross-wind simulator (JAX).",
    )
    parser.add_argument("--version", action="version", version=f"cwjax {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"cwjax.cli._{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    from ..studies._compile_cache import enable_compile_cache
    from ..studies._pool import WorkerError

    enable_compile_cache()  # compile once, ever: $CWJAX_CACHE_DIR (off: CWJAX_CACHE_DIR=off)
    try:
        return int(args.func(args) or 0)
    except ValueError as err:  # bad input: a clear one-line message, no traceback
        print(f"cwjax {args.command}: error: {err}", file=sys.stderr)
        return 2
    except WorkerError as err:  # a run failed (in a worker): which one and why, one line
        print(f"cwjax {args.command}: error: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
