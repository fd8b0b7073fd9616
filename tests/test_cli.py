"""`linguafluid COMMAND`: one entry point that hands each command to its module's own main."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from linguafluid.cli import COMMANDS, main

ROOT = Path(__file__).resolve().parents[1]


def test_the_installed_command_lists_every_command() -> None:
    result = subprocess.run(
        [Path(sys.executable).parent / "linguafluid", "--help"], capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 0
    for command in ("up", "embedder", "sim", "router", "train", "evaluate", "compare", "prompts", "watch"):
        assert f"  {command} " in result.stdout


# an option (or argument) only that command's own parser knows: its help must come from its own module
OWN_OPTION = {
    "up": "--scale",
    "embedder": "--max-specs",
    "sim": "--frame-fps",
    "router": "--listen",
    "credentials": "--renew",
    "watch": "--interval",
    "dashboard": "--port",
    "train": "--resume",
    "run": "--episodes",
    "evaluate": "--env",
    "compare": "runs",
    "prompts": "--candidates",
}


def test_every_command_has_its_own_option_listed() -> None:
    assert set(OWN_OPTION) == set(COMMANDS)


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_command_has_help(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stopped:
        main([command, "--help"])
    assert stopped.value.code == 0
    out = capsys.readouterr().out
    usage = out.split("\n\n")[0]
    assert usage.startswith("usage:") and command in usage  # the command's own usage line, not the dispatcher's
    assert OWN_OPTION[command] in out


def test_commands_reach_their_modules(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["sim", "--task", "nope"])
    # the worker's own parser
    assert "unknown task 'nope'; known: burgers, cylinder, pendulum" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stopped:
        main(["compare", "/no/such/run"])
    assert stopped.value.code == 1 and "has no eval.json" in capsys.readouterr().err  # the trainer's error line
    with pytest.raises(SystemExit) as stopped:
        main(["fly"])
    assert stopped.value.code == 2 and "unknown command 'fly'" in capsys.readouterr().err


def test_up_task_sets_the_trainer_config_and_the_worker_profile(
    monkeypatch: pytest.MonkeyPatch, capsys, tmp_path: Path
) -> None:
    import linguafluid.stack
    from linguafluid.bus.credentials import credential_files

    started: dict[str, object] = {}

    class RecordingStack:
        def __init__(self, compose_file: Path, *, scale: dict, profiles: list[str]) -> None:
            started["profiles"] = profiles
            started["services"] = linguafluid.stack.load_services(compose_file)  # interpolated now, as Stack does
            self.profiles, self.services = profiles, started["services"]  # what `up` reads of a Stack

        def up(self, services: list[str], **_: object) -> int:
            return 0

    monkeypatch.setattr(linguafluid.stack, "Stack", RecordingStack)
    monkeypatch.setenv("LF_TASK", "pendulum")  # recorded, so the value `up` sets is undone after the test
    monkeypatch.setenv("LF_CREDENTIALS_DIR", str(tmp_path / "credentials"))  # `up` writes the credentials there
    with pytest.raises(SystemExit) as stopped:
        main(["up", "--task", "cylinder", "-f", str(ROOT / "docker-compose.yml")])
    assert stopped.value.code == 0 and started["profiles"] == ["cylinder"]
    trainer = started["services"]["trainer"]
    assert "configs/cylinder.yaml" in trainer.command
    written = sorted(p.name for p in (tmp_path / "credentials").iterdir())
    assert written == sorted(credential_files())  # written for the stack
    with pytest.raises(SystemExit) as stopped:
        main(["up", "--task", "juggling"])
    assert stopped.value.code == 2 and "unknown task 'juggling'" in capsys.readouterr().err


def test_up_config_trains_any_gymnasium_id_on_the_generic_worker(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    import linguafluid.stack

    started: dict[str, object] = {}

    class RecordingStack:
        def __init__(self, compose_file: Path, *, scale: dict, profiles: list[str]) -> None:
            started["profiles"] = profiles
            started["services"] = linguafluid.stack.load_services(compose_file)
            self.profiles, self.services = profiles, started["services"]  # what `up` reads of a Stack

        def up(self, services: list[str], **_: object) -> int:
            return 0

    config = tmp_path / "balance.yaml"
    config.write_text(
        "goal: The pole is upright\n"
        "template: {format: 'The pole leans {a:.1f} degrees', quantities: {a: 'abs(obs[2]) * 57.3'}}\n"
        "env: {id: CartPole-v1}\n"
    )
    monkeypatch.setattr(linguafluid.stack, "Stack", RecordingStack)
    for variable in ("LF_TASK", "LF_CONFIG_DIR", "LF_ENV_ID", "LF_ENV_IMPORT"):
        monkeypatch.setenv(variable, "unset")  # recorded, so the values `up` sets are undone after the test
    monkeypatch.setenv("LF_CREDENTIALS_DIR", str(tmp_path / "credentials"))
    with pytest.raises(SystemExit) as stopped:
        main(["up", "--config", str(config), "-f", str(ROOT / "docker-compose.yml")])
    assert stopped.value.code == 0 and started["profiles"] == ["gym"]
    services = started["services"]
    assert str(config.resolve()) in services["trainer"].command
    worker = services["sim-gym"].command
    assert worker[worker.index("--env-id") + 1] == "CartPole-v1"
    assert worker[worker.index("--import") + 1] == "linguafluid"  # nothing to import: the package itself
