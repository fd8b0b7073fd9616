"""The trainer command: failures of the setting are one clear line; bugs keep their traceback."""

from __future__ import annotations

from pathlib import Path

import pytest
from linguafluid.trainer import __main__ as cli
from linguafluid.trainer.remote import WorkerError


def test_operational_failures_are_one_line(tmp_path: Path, capsys, monkeypatch) -> None:
    with pytest.raises(SystemExit) as stopped:
        cli.main(["compare", str(tmp_path)])
    assert stopped.value.code == 1
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "has no eval.json" in err and "Traceback" not in err

    def dead_worker(args) -> None:
        raise WorkerError("w1", "no reply within 1.5 s")

    monkeypatch.setattr(cli, "_compare", dead_worker)
    with pytest.raises(SystemExit):
        cli.main(["compare", str(tmp_path)])
    assert "error: sim worker 'w1': no reply" in capsys.readouterr().err


def test_programming_errors_keep_their_traceback(tmp_path: Path, monkeypatch) -> None:
    def bug(args) -> None:
        raise ValueError("operands could not be broadcast together")

    monkeypatch.setattr(cli, "_compare", bug)
    with pytest.raises(ValueError, match="broadcast"):
        cli.main(["compare", str(tmp_path)])
