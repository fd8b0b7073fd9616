"""Every benchmark script still imports what it names and parses its arguments (`--help`), so a renamed module
breaks the suite instead of the next person who runs `make bench`."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench"
SCRIPTS = sorted(p for p in BENCH.glob("*.py") if not p.name.startswith("_"))

# Each script runs as `__main__` with `--help`, all in one fresh interpreter (one start-up and one import of torch
# for all of them, not one each), and its exit status, output and error come back as JSON.
RUN_ALL = textwrap.dedent(
    """
    import contextlib, io, json, runpy, sys, traceback
    results = {}
    for script in sys.argv[1:]:
        out, err, status = io.StringIO(), io.StringIO(), 0
        sys.argv = [script, "--help"]
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                if script.endswith(".py"):
                    runpy.run_path(script, run_name="__main__")
                else:  # a module, as `python -m` runs it from the repository root
                    runpy.run_module(script, run_name="__main__", alter_sys=True)
            except SystemExit as stop:
                status = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
            except BaseException:
                traceback.print_exc()
                status = 1
        results[script] = {"status": status, "stdout": out.getvalue(), "stderr": err.getvalue()}
    print(json.dumps(results))
    """
)


def help_of(scripts: list[str]) -> dict[str, dict[str, object]]:
    """`--help` of each script (a path) or module (a dotted name), run from the repository root."""
    command = [sys.executable, "-c", RUN_ALL, *scripts]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=BENCH.parent)
    assert result.returncode == 0, result.stderr[-2000:]
    return json.loads(result.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def help_runs() -> dict[str, dict[str, object]]:
    return help_of([str(script) for script in SCRIPTS])


def test_the_benchmarks_are_found() -> None:
    assert {"train.py", "sim.py", "embedder.py", "lbm.py"} <= {p.name for p in SCRIPTS}


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_benchmark_script_imports_and_parses_its_arguments(
    script: Path, help_runs: dict[str, dict[str, object]]
) -> None:
    run = help_runs[str(script)]
    assert run["status"] == 0, str(run["stderr"])[-2000:]
    assert "usage:" in str(run["stdout"])
