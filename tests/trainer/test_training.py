"""Training end to end at tiny budgets: real embedder (MiniLM), real Zenoh workers, real eval files."""

from __future__ import annotations

import csv
import dataclasses
import json
import time
from datetime import UTC, datetime
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from linguafluid.client import RewardClient
from linguafluid.spec.scorer import SpecScorer
from linguafluid.trainer.compare import load_evals, paper_table
from linguafluid.trainer.config import load_config
from linguafluid.trainer.envs import make_vec_env
from linguafluid.trainer.evaluate import evaluate
from linguafluid.trainer.reward import DeferredRewardBuffer, SemanticRewardVecEnv, deferred_reward_kwargs
from linguafluid.trainer.train import TrainOptions, new_run_dir, train
from scipy.stats import kendalltau, spearmanr
from stable_baselines3 import PPO

from tests.sim.workers import workers
from tests.trainer.tiny import tiny_config

ROOT = Path(__file__).resolve().parents[2]
PENDULUM = ROOT / "configs" / "pendulum.yaml"
PAPER_PENDULUM = ROOT / "configs" / "paper" / "pendulum.yaml"
TINY = {"progress_bar": False, "checkpoint_every": 128}


def tiny_options(tmp_path: Path, embedder_url: str, **overrides: object) -> TrainOptions:
    config = tiny_config(PENDULUM, tmp_path, n_steps=128)
    options = {"config_path": config, "timesteps": 256, "runs_dir": tmp_path, "embedder_url": embedder_url, **TINY}
    return TrainOptions(**{**options, **overrides})


def collect_one_rollout(embedder_url: str, deferred: bool) -> tuple[PPO, SemanticRewardVecEnv]:
    config = load_config(PENDULUM)
    venv = make_vec_env(config, local=True, n_envs=2)
    client = RewardClient(embedder_url)
    wrapper = SemanticRewardVecEnv(venv, SpecScorer(config.reward_spec(), client), deferred=deferred, chunk=64)
    buffer = deferred_reward_kwargs(wrapper) if deferred else {}
    model = PPO(
        "MlpPolicy",
        wrapper,
        n_steps=128,
        batch_size=64,
        seed=3,
        device="cpu",
        policy_kwargs={"net_arch": [8]},
        **buffer,
    )
    model.learn(256)  # two rollouts of 128 steps x 2 envs: episode ends (truncation bootstrap) included at 200
    wrapper.close()
    return model, wrapper


def test_deferred_rewards_equal_synchronous_ones(embedder_url: str) -> None:
    synchronous, synchronous_wrapper = collect_one_rollout(embedder_url, deferred=False)
    deferred, deferred_wrapper = collect_one_rollout(embedder_url, deferred=True)
    np.testing.assert_allclose(deferred.rollout_buffer.rewards, synchronous.rollout_buffer.rewards, atol=1e-6)
    np.testing.assert_allclose(deferred.rollout_buffer.returns, synchronous.rollout_buffer.returns, atol=1e-5)
    assert np.all(deferred.rollout_buffer.rewards > 0.5)  # real cosines, not placeholders
    assert isinstance(deferred.rollout_buffer, DeferredRewardBuffer)
    # the buffer keeps the rollout's semantic rewards (no time-limit truncation in these 128 steps to add to them)
    semantic = deferred.rollout_buffer.semantic_rewards
    np.testing.assert_array_equal(semantic.astype(np.float32), deferred.rollout_buffer.rewards)  # SB3 keeps float32
    # the dashboard's samples: env 0's last 8 states with their own rewards, the same whether deferred or not
    samples = deferred_wrapper.samples
    assert len(samples) == 8 and samples == synchronous_wrapper.samples
    np.testing.assert_allclose([s[1] for s in samples], deferred.rollout_buffer.semantic_rewards[-8:, 0], atol=1e-6)
    assert all(sentence.startswith("The pendulum") and physical < 0 for sentence, _, physical in samples)


def test_remote_semantic_training_evaluation_and_table(tmp_path: Path, embedder_url: str) -> None:
    with workers("pendulum", [("t0", 2), ("t1", 2)]) as procs:
        options = tiny_options(
            tmp_path, embedder_url, connect=[p.endpoint for p in procs], min_workers=2, timesteps=1024
        )
        run = train(options)
    assert run.name.startswith("pendulum__semantic__0__")
    meta = json.loads((run / "run.json").read_text())
    assert meta["timesteps"] >= 1024 and meta["reward"] == "semantic" and not meta["local"]
    assert (run / "model.zip").exists() and (run / "config.yaml").exists()
    progress = (run / "progress.csv").read_text()
    assert "rollout/semantic_reward_mean" in progress and "rollout/ep_rew_mean" in progress
    physical = train(tiny_options(tmp_path, embedder_url, reward="physical", local=True))
    results = [evaluate(r, episodes=2, embedder_url=embedder_url) for r in (run, physical)]
    for result, folder in zip(results, (run, physical), strict=True):
        assert result["episodes"] == 2 and len(result["returns"]) == 2
        assert -2000 < result["physical_return_mean"] < 0
        for statistic in ("kendall_tau", "spearman_rho"):  # one per episode, and the mean is theirs
            assert len(result[statistic]) == 2
            assert result[f"{statistic}_mean"] == pytest.approx(np.nanmean(result[statistic]), nan_ok=True)
        assert (folder / "eval.json").exists() and (folder / "plots" / "rollout.png").exists()
        assert (folder / "plots" / "final-frame.png").read_bytes().startswith(b"\x89PNG")
    # the first rollout's return, tau and rho again, from outside the trainer: a plain gymnasium rollout of the
    # policy loaded with plain SB3, scored through the embedder's reward-spec route, ranked by scipy
    model = PPO.load(run / "model.zip", device="cpu")
    env = gym.make("Pendulum-v1")
    obs, _ = env.reset(seed=10_000)
    observations, rewards, done = [], [], False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(model.predict(obs, deterministic=True)[0])
        observations.append(obs)
        rewards.append(float(reward))
        done = terminated or truncated
    with RewardClient(embedder_url) as client:
        semantic = client.score(client.register(PENDULUM), observations).rewards
    assert results[0]["returns"][0] == pytest.approx(sum(rewards))
    assert results[0]["kendall_tau"][0] == pytest.approx(kendalltau(semantic, rewards).statistic, nan_ok=True)
    assert results[0]["spearman_rho"][0] == pytest.approx(spearmanr(semantic, rewards).statistic, nan_ok=True)
    table = paper_table(load_evals([run, physical]))
    row = table.splitlines()[2]
    assert row.startswith("| pendulum | default |") and f"{results[0]['physical_return_mean']:.1f}" in row
    assert f"{results[1]['physical_return_mean']:.1f}" in row


def test_resume_continues_from_the_last_checkpoint(tmp_path: Path, embedder_url: str, caplog) -> None:
    caplog.set_level("INFO", logger="linguafluid.trainer")
    run = train(tiny_options(tmp_path, embedder_url, local=True, timesteps=200))  # whole rollouts: 256 steps
    progress = [r.getMessage() for r in caplog.records if r.getMessage().startswith("step ")]
    assert progress and progress[-1].startswith("step 256/200 (128%)") and "steps/s" in progress[-1]
    assert progress[-1].endswith("ETA 0 min")  # past the total nothing is left, never a negative time
    checkpoints = sorted((run / "checkpoints").glob("*.zip"))
    assert checkpoints, "checkpoints are written during training"
    (run / "checkpoints" / "rl_model_256_steps.zip").unlink()  # as if the session had stopped before it
    options = tiny_options(tmp_path, embedder_url, local=False, timesteps=512, resume=run, seed=7, reward="physical")
    asked = dataclasses.replace(options)
    resumed = train(options)  # the run's own reward, seed and kind of envs (local), whatever the options said
    assert resumed == run and options == asked, "train() changed the options it was given"
    meta = json.loads((run / "run.json").read_text())
    assert meta["timesteps"] == 512
    assert PPO.load(run / "model.zip").num_timesteps == 512
    # progress.csv keeps the rollouts before the checkpoint it resumed from (128), drops the one after it (the
    # first session's 256, done again), and goes on
    with (run / "progress.csv").open() as file:
        steps = [int(float(row["time/total_timesteps"])) for row in csv.DictReader(file)]
    assert steps == [128, 256, 384, 512]


def test_a_session_cut_off_between_checkpoints_leaves_the_record_of_the_last_one(
    tmp_path: Path, embedder_url: str, monkeypatch
) -> None:
    from linguafluid.trainer.rollout_logger import RolloutLogger

    def stop_at_300(self: RolloutLogger) -> bool:
        if self.model.num_timesteps >= 300:  # between the checkpoints at 256 and 384
            raise KeyboardInterrupt
        return True

    with monkeypatch.context() as patched:
        patched.setattr(RolloutLogger, "_on_step", stop_at_300)
        with pytest.raises(KeyboardInterrupt):
            train(tiny_options(tmp_path, embedder_url, local=True, timesteps=512))
    (run,) = [path for path in tmp_path.iterdir() if path.is_dir()]  # the run folder, beside the tiny config
    cut = json.loads((run / "run.json").read_text())
    assert cut["timesteps"] == 256 and cut["wall_time_s"] > 0 and cut["env_steps_per_s"] > 0
    assert "finished" not in cut and "checkpointed" in cut  # a session that did not end says so
    assert cut["embedder_cache_hit_rate"] >= 0
    time.sleep(1.0)  # the records' times are to the second
    resumed_at = datetime.now(UTC).isoformat(timespec="seconds")
    train(tiny_options(tmp_path, embedder_url, local=True, timesteps=512, resume=run))
    ended = json.loads((run / "run.json").read_text())
    assert ended["timesteps"] == 512 and "finished" in ended
    assert ended["checkpointed"] >= resumed_at  # the second session's last checkpoint, not the first's
    assert ended["wall_time_s"] > cut["wall_time_s"]  # both sessions counted
    second_session = ended["wall_time_s"] - cut["wall_time_s"]
    assert ended["env_steps_per_s"] == pytest.approx(256 / second_session, rel=0.05)  # from 256, not from 0


def test_compare_refuses_runs_without_evaluation(tmp_path: Path) -> None:
    (tmp_path / "run").mkdir()
    with pytest.raises(FileNotFoundError, match="evaluate"):
        load_evals([tmp_path / "run"])


def test_a_transform_chosen_in_the_config_shapes_the_training_reward(embedder_url: str, tmp_path: Path) -> None:
    text = PAPER_PENDULUM.read_text() + (
        "reward_transform:\n  kind: minmax\n"
        '  best: "The state is at angle = 0.00, theta_dot = 0.00"\n'
        '  worst: "The state is at angle = 3.14, theta_dot = 8.00"\n'
    )
    path = tmp_path / "pendulum-minmax.yaml"
    path.write_text(text)
    config = load_config(path)
    transform = config.reward_transform
    venv = make_vec_env(config, local=True, n_envs=2)
    client = RewardClient(embedder_url)
    wrapper = SemanticRewardVecEnv(venv, SpecScorer(config.reward_spec(), client), deferred=False)
    wrapper.seed(0)
    wrapper.reset()
    _, rewards, _, infos = wrapper.step(np.zeros((2, 1), np.float32))
    expected = client.rewards(config.goal, [info["description"] for info in infos], transform=transform)
    np.testing.assert_allclose(rewards, expected, rtol=1e-6)
    raw = client.rewards(config.goal, [info["description"] for info in infos])
    assert not np.allclose(rewards, raw)  # rescaled, not the raw cosine
    wrapper.close()
    path.write_text(PAPER_PENDULUM.read_text() + "reward_transform:\n  kind: projection\n")
    with pytest.raises(ValueError, match="baseline"):
        load_config(path)


def test_evaluation_with_env_overrides_is_saved_beside_the_plain_one(tmp_path: Path, embedder_url: str) -> None:
    from linguafluid.sim.tasks import parse_make_argument

    run = train(tiny_options(tmp_path, embedder_url, reward="physical", local=True))
    plain = evaluate(run, episodes=1, embedder_url=embedder_url)
    heavy = evaluate(run, episodes=1, embedder_url=embedder_url, env_overrides=dict([parse_make_argument("g=20.0")]))
    assert heavy["env_overrides"] == {"g": 20.0} and plain["env_overrides"] == {}
    assert json.loads((run / "eval.json").read_text())["env_overrides"] == {}
    assert json.loads((run / "eval-g-20.0.json").read_text())["returns"] == heavy["returns"]
    assert (run / "plots" / "g-20.0" / "rollout.png").exists()
    assert heavy["returns"] != plain["returns"]  # the override reached the env
    with pytest.raises(ValueError, match="KEY=VALUE"):
        parse_make_argument("xi0")


def test_policies_load_for_evaluation_whatever_buffer_they_trained_with(tmp_path: Path) -> None:
    """A file saved with the deferred-reward buffer named in it (as plain PPO saves it) still loads for inference,
    and TrainingPPO's own saves leave the buffer and its live reward source out."""
    import gymnasium as gym
    from linguafluid.trainer.evaluate import load_policy
    from linguafluid.trainer.train import TrainingPPO

    env = gym.make("Pendulum-v1")
    buffer = {"rollout_buffer_class": DeferredRewardBuffer, "rollout_buffer_kwargs": {"reward_source": "a source"}}
    PPO("MlpPolicy", env, n_steps=64, batch_size=64, device="cpu", **buffer).save(tmp_path / "old.zip")
    TrainingPPO("MlpPolicy", env, n_steps=64, batch_size=64, device="cpu", **buffer).save(tmp_path / "new.zip")
    for name in ("old.zip", "new.zip"):
        policy = load_policy(tmp_path / name)
        assert type(policy.rollout_buffer) is not DeferredRewardBuffer
        action, _ = policy.predict(env.observation_space.sample(), deterministic=True)
        assert env.action_space.contains(action)
    import zipfile

    saved = zipfile.ZipFile(tmp_path / "new.zip").read("data").decode()
    assert "rollout_buffer_kwargs" not in saved and "a source" not in saved


def test_runs_started_in_the_same_second_get_their_own_folders(tmp_path: Path) -> None:
    name = "burgers__semantic__0__20261213-115930"
    folders = [new_run_dir(tmp_path / "runs", name) for _ in range(3)]
    assert [f.name for f in folders] == [name, f"{name}-2", f"{name}-3"]
    assert all(f.is_dir() for f in folders)
