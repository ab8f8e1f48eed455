"""Test-wide JAX settings: float64 and strict rank promotion, set once; a persistent
compilation cache shared by the pytest-xdist workers; studies in one process by default.

Compile cache: `$CWJAX_CACHE_DIR` if set (a developer keeps compiles between sessions with
e.g. `CWJAX_CACHE_DIR=~/.cache/cwjax/jax`), else a fresh temporary directory per pytest
session, made by the controlling process before the xdist workers start (they inherit it
through the environment, so a program compiled by one worker is loaded by the other) and
removed at the end. `CWJAX_CACHE_DIR=off` turns it off. `CWJAX_WORKERS` defaults to 1 here
(the xdist workers already use the cores; tests that exercise `--workers` pass it).

Diagnostics: with `CWJAX_COMPILE_LOG=DIR` set, every JAX trace/lowering/compile longer than
0.5 s is appended to `DIR/compiles-<pid>.tsv` (test id, stage, seconds, jitted function),
so the cost of the suite's compiles can be attributed per test file (`benchmarks/README.md`,
test-suite time) and a program compiled twice is seen by its name.

Order: the slowest files first (`SLOW_FILES_FIRST`), for xdist's `--dist loadfile`.
"""

import os
import shutil
import tempfile

# strict rank promotion in spawned `--workers` processes too (they read it from the env)
os.environ.setdefault("JAX_NUMPY_RANK_PROMOTION", "raise")

import jax  # noqa: E402
import pytest  # noqa: E402

jax.config.update("jax_enable_x64", True)
jax.config.update("jax_numpy_rank_promotion", "raise")

_SESSION_CACHE = "CWJAX_TEST_SESSION_CACHE"  # set when this session made the directory
os.environ.setdefault("CWJAX_WORKERS", "1")
if not os.environ.get("CWJAX_CACHE_DIR"):
    os.environ["CWJAX_CACHE_DIR"] = tempfile.mkdtemp(prefix="cwjax-test-cache-")
    os.environ[_SESSION_CACHE] = os.environ["CWJAX_CACHE_DIR"]

from cwjax.parallel import enable_compile_cache  # noqa: E402

enable_compile_cache()


def pytest_unconfigure(config):
    made = os.environ.get(_SESSION_CACHE)
    if made and not hasattr(config, "workerinput"):  # the controller (or a plain run)
        shutil.rmtree(made, ignore_errors=True)


_LOG_DIR = os.environ.get("CWJAX_COMPILE_LOG")
_current = {"test": "(collection)"}

if _LOG_DIR:
    import jax.monitoring

    _STAGES = {
        "/jax/core/compile/jaxpr_trace_duration": "trace",
        "/jax/core/compile/jaxpr_to_mlir_module_duration": "lower",
        "/jax/core/compile/backend_compile_duration": "compile",
    }

    def _listener(event, duration, fun_name="", **_):
        stage = _STAGES.get(event)
        if stage is not None and duration > 0.5:
            os.makedirs(_LOG_DIR, exist_ok=True)
            path = os.path.join(_LOG_DIR, f"compiles-{os.getpid()}.tsv")
            with open(path, "a") as f:
                f.write(f"{_current['test']}\t{stage}\t{duration:.2f}\t{fun_name}\n")

    jax.monitoring.register_event_duration_secs_listener(_listener)


# The slowest files first, then the rest in collection order (measured 2026-12-22: seconds
# of one xdist worker, mostly compiles). With `--dist loadfile --no-loadscope-reorder`
# (dev.py) xdist hands the files to its workers in this order, so the long ones start at
# once and the many quick files fill in at the end (longest first). xdist's own order is by
# number of tests per file, which put these few-test files (scale-out, the risk notebook,
# the formulations, the pipeline) last, where one of them alone set the suite's tail.
SLOW_FILES_FIRST = (
    "test_scale_out.py",
    "test_pipeline.py",
    "test_simulate.py",
    "test_deck.py",
    "test_risk_notebook.py",
    "test_formulations.py",  # after test_simulate: it loads that file's reference program
    "test_sensitivity.py",
    "test_vehicle.py",
    "test_cwc.py",
    "test_paper.py",
    "test_risk.py",
    "test_deck_tracks.py",
    "test_studies.py",
    "test_pipeline_layouts.py",
    "test_vehicle_reference.py",
    "test_paper_notebook.py",
    "test_vehicle_class365.py",
)


def pytest_collection_modifyitems(config, items):
    rank = {name: i for i, name in enumerate(SLOW_FILES_FIRST)}
    # a stable sort: the tests of a file stay together and in their order
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item):
    _current["test"] = item.nodeid
