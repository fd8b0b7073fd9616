"""The trainer command: failures of the setting are one clear line; bugs keep their traceback."""

from __future__ import annotations

from pathlib import Path

import pytest
from linguafluid.trainer import __main__ as cli
from linguafluid.trainer.vecenvs.remote import WorkerError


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


def test_the_training_flags_are_the_options_fields(monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys) -> None:
    """`train` and `run` take one flag per TrainOptions field that has one, and the options they build are what the
    flags say, each unset one at its field's default (runs_dir: LF_RUNS_DIR)."""
    from dataclasses import fields

    from linguafluid.trainer.options import TrainOptions

    monkeypatch.setenv("LF_RUNS_DIR", str(tmp_path / "elsewhere"))
    argv = ["--config", "c.yaml", "--seed", "3", "--envs", "2", "--no-overlap", "--no-progress", "--local"]
    endpoints = ["--connect", "tcp/a:1", "--connect", "tcp/b:2", "--embedder", "http://e:1,http://f:2"]
    given = cli.train_options(cli.parse_arguments(["train", *argv, *endpoints]))
    plain = cli.train_options(cli.parse_arguments(["train", "--config", "c.yaml"]))
    assert (given.config_path, given.seed, given.n_envs, given.overlap_steps, given.progress_bar) == (
        Path("c.yaml"),
        3,
        2,
        False,
        False,
    )
    assert given.local and given.connect == ["tcp/a:1", "tcp/b:2"] and given.embedder_url == "http://e:1,http://f:2"
    defaults = TrainOptions.from_environment()  # each field's variable, else its default
    assert defaults.runs_dir == tmp_path / "elsewhere" and TrainOptions().runs_dir == Path("runs")
    for option in fields(TrainOptions):
        if option.name != "config_path":
            assert getattr(plain, option.name) == getattr(defaults, option.name), option.name
    assert plain.runs_dir == tmp_path / "elsewhere"
    flags = [
        (option.metadata["flag"], option.metadata["argparse"].get("only"))
        for option in fields(TrainOptions)
        if "flag" in option.metadata
    ]
    for command in ("train", "run"):
        with pytest.raises(SystemExit):
            cli.main([command, "--help"])
        shown = capsys.readouterr().out
        assert all(flag in shown for flag, only in flags if only in (None, command)), shown
    with pytest.raises(SystemExit) as refused:  # --resume is train's alone
        cli.main(["run", "--config", "c.yaml", "--resume", "r"])
    assert refused.value.code == 2
