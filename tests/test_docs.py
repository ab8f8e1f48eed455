"""The documentation site builds with `mkdocs build --strict` (mkdocs.yml, issue 14 item 7).

`--strict` turns every warning into a failure: a broken relative link or anchor, a page
missing from the nav or a nav entry without its file, a snippet include that is not there
(docs/index.md includes README.md), a mkdocstrings object that griffe cannot find or a
docstring it cannot parse. The notebooks are rendered as stored (`execute: false`) and the
API pages come from griffe's static analysis of the source: the build imports neither JAX
nor cwjax. About 15 s on the 2-core CPU.
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
MKDOCS = pathlib.Path(sys.executable).with_name("mkdocs.exe" if os.name == "nt" else "mkdocs")


def _build(site_dir: pathlib.Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1", PYTHONWARNINGS="ignore")
    return subprocess.run(
        [str(MKDOCS), "build", "--strict", "--config-file", str(ROOT / "mkdocs.yml")]
        + ["--site-dir", str(site_dir)],
        cwd=ROOT,  # pymdownx.snippets resolves README.md from the project root
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_docs_build_strict(tmp_path):
    # not a skip: the dev extra installs mkdocs, so a missing one is a broken environment
    assert MKDOCS.exists(), f"{MKDOCS} missing: pip install -e '.[docs]' (also in '.[dev]')"
    site = tmp_path / "site"
    proc = _build(site)
    log = proc.stdout + proc.stderr
    problems = [line for line in log.splitlines() if line.startswith(("WARNING", "ERROR"))]
    assert proc.returncode == 0 and not problems, "mkdocs build --strict failed:\n" + (
        "\n".join(problems) or log[-4000:]
    )
    # every page of the nav was written, the API pages carry the documented objects and the
    # notebooks were rendered (not just copied)
    for page in ("index.html", "api/index.html", "api/wind/index.html", "wind/index.html"):
        assert (site / page).is_file(), page
    assert 'id="cwjax.pipeline.RunSpec"' in (site / "api/pipeline/index.html").read_text()
    assert 'id="cwjax.solve.simulate"' in (site / "api/solve/index.html").read_text()
    notebook = (site / "notebooks/paper_study/index.html").read_text()
    assert 'class="jp-Notebook"' in notebook and "The paper study step by step" in notebook
