#!/usr/bin/env python3
"""Set-up and entry point for the README's two commands; needs only Python ≥ 3.11 and pip.

    python3 dev.py main    # make/refresh .venv, then run the main job on built-in defaults
    python3 dev.py test    # make/refresh .venv, then ruff + the whole test suite

The virtual environment lives in `.venv` at the project root. It is (re)installed whenever
`pyproject.toml` changes (a hash stamp in `.venv/.cwjax-stamp`), so both commands work on a
fresh clone and are quick on a warm one. Extra arguments after the command are passed on
(`python3 dev.py main --out results`, `python3 dev.py test -k wind`).
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
PY = BIN / "python"
STAMP = VENV / ".cwjax-stamp"

# The main job: the paper study replaces `wind` once it exists.
MAIN_COMMAND = ["paper"]


def _run(cmd: list[str]) -> None:
    print("+", " ".join(str(c) for c in cmd), flush=True)
    code = subprocess.call([str(c) for c in cmd], cwd=ROOT)
    if code != 0:
        sys.exit(code)


def ensure_env() -> None:
    if sys.version_info < (3, 11):  # noqa: UP036 (dev.py runs on the system Python)
        sys.exit(f"cwjax needs Python >= 3.11; this is {sys.version.split()[0]}")
    digest = hashlib.sha256((ROOT / "pyproject.toml").read_bytes()).hexdigest()
    if PY.exists() and STAMP.exists() and STAMP.read_text().strip() == digest:
        return
    if not PY.exists():
        print(f"creating virtual environment in {VENV}", flush=True)
        venv.EnvBuilder(with_pip=True, clear=False).create(VENV)
    _run([PY, "-m", "pip", "install", "--quiet", "--upgrade", "pip"])
    _run([PY, "-m", "pip", "install", "--quiet", "-e", ".[dev]"])
    STAMP.write_text(digest + "\n")


def main(argv: list[str]) -> None:
    if not argv or argv[0] not in {"main", "test", "env"}:
        sys.exit(__doc__)
    ensure_env()
    what, rest = argv[0], argv[1:]
    if what == "main":
        _run([BIN / "cwjax", *MAIN_COMMAND, *rest])
    elif what == "test":
        _run([BIN / "ruff", "check", "."])
        _run([BIN / "ruff", "format", "--check", "."])
        # pytest exits 5 when it collects no test: that is a failure here, as any non-zero.
        # Files in the collection order of tests/conftest.py (the slowest first), not
        # xdist's default order by number of tests per file.
        _run([PY, "-m", "pytest", "-n", "2", "--dist", "loadfile", "--no-loadscope-reorder", *rest])


if __name__ == "__main__":
    main(sys.argv[1:])
