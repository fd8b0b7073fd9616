"""Every benchmark script still imports what it names and parses its arguments (`--help`), so a renamed module
breaks the suite instead of the next person who runs `make bench`."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench"
SCRIPTS = sorted(p for p in BENCH.glob("*.py") if not p.name.startswith("_"))


def test_the_benchmarks_are_found() -> None:
    assert {"train.py", "sim.py", "embedder.py", "lbm.py"} <= {p.name for p in SCRIPTS}


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_benchmark_script_imports_and_parses_its_arguments(script: Path) -> None:
    result = subprocess.run([sys.executable, str(script), "--help"], capture_output=True, text=True, timeout=180)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "usage:" in result.stdout


def test_the_open_loop_study_reads_its_cases_and_refuses_malformed_ones() -> None:
    sys.path.insert(0, str(BENCH))
    try:
        from cylinder_open_loop import schedule
    finally:
        sys.path.remove(str(BENCH))
    assert schedule("22") == (22.0, 0, 22.0)
    assert schedule("10:20,22") == (10.0, 20, 22.0)
    for bad in ("ten", "10:20", "10:x,22"):
        with pytest.raises(SystemExit, match="a case is 'xi' or 'xi1:k,xi2'"):
            schedule(bad)
