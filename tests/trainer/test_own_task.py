"""A task the project does not ship, end to end: `prompts propose` on CartPole-v1 (real rollouts, the real
MiniLM embedder) ranks candidate specs and writes the winner as a config; that config trains on a generic worker
over Zenoh and in-process, is evaluated on unseen seeds, and has its own row in the results table."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from linguafluid.trainer.__main__ import main
from linguafluid.trainer.compare import load_evals, paper_table
from linguafluid.trainer.config import load_config
from linguafluid.trainer.evaluate import evaluate
from linguafluid.trainer.train import TrainOptions, train

from tests.sim.workers import workers
from tests.trainer.tiny import tiny_config

TINY = {"progress_bar": False, "checkpoint_every": 10_000}


@pytest.fixture(scope="module")
def proposal(tmp_path_factory: pytest.TempPathFactory, embedder_url: str) -> Path:
    out = tmp_path_factory.mktemp("proposals") / "cartpole"
    main(
        [
            "prompts",
            "propose",
            "--env-id",
            "CartPole-v1",
            "--goal",
            "The pole stands upright on the cart",
            "--quantity",
            "pole_angle=abs(obs[2]) * 57.29578@0",
            "--rollout-steps",
            "3000",
            "--states",
            "300",
            "--out",
            str(out),
            "--embedder",
            embedder_url,
        ]
    )
    return out


def test_propose_ranks_judged_candidates_and_writes_the_winner_as_a_config(proposal: Path) -> None:
    summary = json.loads((proposal / "proposals.json").read_text())
    assert summary["env_id"] == "CartPole-v1" and summary["termination"] == "failure"
    assert summary["termination_source"] == "detected" and summary["terminations_seen"] > 0
    # CartPole pays +1 a step whatever the state: the words are ranked against the pole's distance to upright
    assert summary["proxy"].startswith("minus the distance to the targets")
    candidates = summary["proposals"]
    assert [c["rank"] for c in candidates] == list(range(1, len(candidates) + 1)) and len(candidates) == 39
    assert all("quits" not in c["verdict"] for c in candidates)  # shifted where the rewards went below 0
    assert candidates[0]["verdict"] == "ok" and candidates[0]["kendall_tau"] > 0.5
    config = load_config(proposal / "config.yaml")  # the winner, as written
    assert config.reward_spec().id == candidates[0]["id"] and config.label == "proposal #1"
    assert config.env.id == "CartPole-v1" and config.env.n_envs == 8 and config.ppo.n_steps == 32  # RL-Zoo's
    report = (proposal / "report.md").read_text()
    assert "| 1 | " in report and "termination detected: the env ends an episode on failure" in report


def test_the_winner_trains_on_a_generic_worker_and_gets_its_own_table_row(
    proposal: Path, tmp_path: Path, embedder_url: str
) -> None:
    config = tiny_config(proposal / "config.yaml", tmp_path, n_steps=64)
    with workers("CartPole-v1", [("g0", 8)], extra=["--env-id", "CartPole-v1"]) as procs:
        semantic = train(
            TrainOptions(
                config_path=config,
                timesteps=512,
                runs_dir=tmp_path,
                embedder_url=embedder_url,
                connect=[procs[0].endpoint],
                **TINY,
            )
        )
    physical = train(
        TrainOptions(config_path=config, reward="physical", local=True, timesteps=512, runs_dir=tmp_path, **TINY)
    )
    record = json.loads((semantic / "run.json").read_text())
    assert semantic.name.startswith("CartPole-v1__semantic__0__") and not record["local"]
    assert record["reward_label"] == "proposal #1" and record["spec_id"] == load_config(config).reward_spec().id
    for run in (semantic, physical):
        result = evaluate(run, episodes=2, embedder_url=embedder_url)
        assert len(result["returns"]) == len(result["terminated"]) == 2
        assert all(1 <= r <= 500 for r in result["returns"])  # CartPole: +1 a step, at most 500
        assert (run / "plots" / "rollout.png").exists()
        assert (run / "plots" / "final-frame.png").read_bytes().startswith(b"\x89PNG")  # render(), rgb_array
    rows = paper_table(load_evals([semantic, physical])).splitlines()[2:]
    assert len(rows) == 1 and rows[0].startswith("| CartPole-v1 | proposal #1 |") and rows[0].endswith("1 / 1 |")
    saved = yaml.safe_load((semantic / "config.yaml").read_text())
    assert saved["task"] == "CartPole-v1" and saved["env"]["id"] == "CartPole-v1"


@pytest.mark.parametrize(("env_id", "ends_on"), [("MountainCarContinuous-v0", "success"), ("CartPole-v1", "failure")])
def test_how_an_env_terminates_is_read_off_seeded_rollouts(env_id: str, ends_on: str) -> None:
    """The held-random policy reaches MountainCarContinuous's flag within 6,000 steps (per-step noise alone does
    not); CartPole's pole falls under either."""
    import gymnasium as gym
    import numpy as np
    from linguafluid.spec.judging import termination_of
    from linguafluid.trainer.prompts.sampling import rollout_states

    samples = rollout_states(lambda: gym.make(env_id), 12000, policies=("random", "held"), seed=0)
    rewards = np.array([s.physical for s in samples])
    ended = np.array([s.terminated for s in samples])
    assert termination_of(rewards, ended) == ends_on
    by_policy = {p: sum(s.terminated for s in samples if s.policy == p) for p in ("random", "held")}
    assert by_policy["held"] > 0


def test_the_committed_acrobot_proposal_is_what_propose_gives(mpnet_embedder_url: str) -> None:
    """docs/results/proposals/Acrobot-v1 re-checked from what it records (goal, quantity, defaults), with the
    paper's model: the same winner and template, its shift within what bf16 against fp32 moves a cosine."""
    from linguafluid.client import RewardClient
    from linguafluid.spec.quantities import Quantity
    from linguafluid.trainer.prompts.propose import propose

    committed = Path(__file__).resolve().parents[2] / "docs" / "results" / "proposals" / "Acrobot-v1"
    record = json.loads((committed / "proposals.json").read_text())
    with RewardClient(mpnet_embedder_url, timeout_s=600) as client:
        run = propose(record["env_id"], record["goal"], [Quantity(**q) for q in record["quantities"]], client=client)
    assert (run.judged_states, run.termination) == (record["judged_states"], record["termination"])
    best, shipped = run.ranked[0], record["proposals"][0]
    assert best.name == shipped["name"] and best.verdict == "ok"
    assert best.spec.template.model_dump() == shipped["spec"]["template"]
    assert abs(best.spec.transform.shift - shipped["spec"]["transform"]["shift"]) < 0.005
    assert load_config(committed / "config.yaml").reward_spec().template == best.spec.template


def test_a_proxy_that_ranks_nothing_is_said_in_the_report() -> None:
    import numpy as np
    from linguafluid.proto.rest import ProposalRecord
    from linguafluid.spec.proposals import build_candidates, rank
    from linguafluid.spec.quantities import Quantity
    from linguafluid.trainer.prompts.proposal_files import report_markdown
    from linguafluid.trainer.prompts.propose import ProposalRun

    observations = np.random.default_rng(0).normal(size=(50, 2))
    quantities = [Quantity("x", "obs[0]")]
    proposals = build_candidates("g", quantities, observations, None, np.ones(50))
    scored = rank(proposals, [observations[:, 0] for _ in proposals.candidates])
    ranked = [ProposalRecord.model_validate(c.summary()) for c in scored]
    run = ProposalRun(
        "CartPole-v1",
        "the env's own reward",
        ranked,
        "g",
        quantities,
        None,
        np.ones(50),
        0.0,
        50,
        50,
        0,
        "never seen",
        1.0,
        9,
    )
    assert "is the same for every judged state: nothing ranks the candidates" in report_markdown(run)


def test_train_takes_an_env_id_and_a_spec_without_a_config(
    proposal: Path, tmp_path: Path, embedder_url: str, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "spec.json"
    spec.write_text(load_config(proposal / "config.yaml").reward_spec().model_dump_json(exclude_none=True))
    arguments = ["--local", "--timesteps", "64", "--runs", str(tmp_path / "runs"), "--no-progress"]
    main(["train", "--env-id", "CartPole-v1", "--spec", str(spec), "--embedder", embedder_url, *arguments])
    (run,) = (tmp_path / "runs").iterdir()
    saved = load_config(run / "config.yaml")
    assert saved.env.id == "CartPole-v1" and saved.env.n_envs == 8  # RL-Zoo's settings for the id
    assert json.loads((run / "run.json").read_text())["spec_id"] == saved.reward_spec().id
    with pytest.raises(SystemExit) as stopped:
        main(["train", "--env-id", "CartPole-v1", *arguments])
    error = capsys.readouterr().err
    assert stopped.value.code == 2 and "--env-id needs --spec SPEC (the semantic reward), or --reward physical" in error
