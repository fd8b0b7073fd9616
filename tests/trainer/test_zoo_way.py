"""Training any id the RL-Zoo way: `--env-id ID --reward physical` without a spec, `--spec CONFIG` keeping its
label, RL-Zoo's own hyperparameter file read (normalize, linear schedules, policy arguments), VecNormalize saved
beside the model and applied where the policy acts, and the zero- and random-action baselines of `evaluate`."""

from __future__ import annotations

import gc
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml
from linguafluid.trainer.__main__ import parse_arguments, train_options
from linguafluid.trainer.config import LinearSchedule, PPOConfig
from linguafluid.trainer.evaluate import BASELINE_EPISODES, evaluate, load_policy
from linguafluid.trainer.normalization import STATISTICS_FILE, NormalizedPolicy
from linguafluid.trainer.train import train
from linguafluid.trainer.zoo import ZooError, policy_kwargs, zoo_entry, zoo_file, zoo_ppo

ROOT = Path(__file__).resolve().parents[2]


def test_rl_zoos_own_file_is_read() -> None:
    assert zoo_file() is not None  # rl_zoo3's hyperparams/ppo.yml (make setup installs the package)
    ppo, n_envs, timesteps = zoo_ppo("MountainCarContinuous-v0")
    assert (n_envs, timesteps) == (1, 20_000)
    assert ppo["normalize"] and not ppo["ortho_init"] and ppo["log_std_init"] == -3.29 and ppo["use_sde"]
    cartpole, n_envs, _ = zoo_ppo("CartPole-v1")
    assert n_envs == 8 and cartpole["learning_rate"] == "lin_0.001" and cartpole["clip_range"] == "lin_0.2"
    assert zoo_entry("InvertedDoublePendulum-v5")[0] == "InvertedDoublePendulum-v2"  # the newest version it tunes
    assert zoo_ppo("InvertedDoublePendulum-v5")[0]["normalize"]
    assert zoo_ppo("controlgym/Burgers-v0") == (PPOConfig().model_dump(), 1, 1_000_000)  # not tuned: the paper's


def test_policy_kwargs_are_read_by_syntax_tree_and_what_configs_lack_is_refused() -> None:
    text = "dict(log_std_init=-2, ortho_init=False, activation_fn=nn.ReLU, net_arch=dict(pi=[256, 256], vf=[64]))"
    fields = policy_kwargs("HalfCheetah-v4", text)
    assert fields == {
        "log_std_init": -2,
        "ortho_init": False,
        "activation_fn": "relu",
        "net_arch": {"pi": [256, 256], "vf": [64]},
    }
    kwargs = PPOConfig(**fields).sb3_kwargs()["policy_kwargs"]
    assert kwargs["net_arch"] == {"pi": [256, 256], "vf": [64]} and kwargs["activation_fn"].__name__ == "ReLU"
    with pytest.raises(ZooError, match="'features_extractor_class' is not carried"):
        policy_kwargs("X-v0", "dict(features_extractor_class=Custom)")
    with pytest.raises(ZooError, match=r"activation nn\.ELU"):
        policy_kwargs("X-v0", "dict(activation_fn=nn.ELU)")


def test_a_linear_schedule_falls_to_zero_with_progress() -> None:
    kwargs = PPOConfig(learning_rate="lin_0.001", clip_range="lin_0.2").sb3_kwargs()
    assert isinstance(kwargs["learning_rate"], LinearSchedule)
    assert kwargs["learning_rate"](1.0) == 0.001 and kwargs["learning_rate"](0.25) == 0.00025
    assert kwargs["clip_range"](0.5) == 0.1


def test_env_id_alone_trains_on_the_physical_reward_and_a_config_as_spec_keeps_its_label(tmp_path: Path) -> None:
    options = train_options(parse_arguments(["train", "--env-id", "controlgym/Wave-v0", "--reward", "physical"]))
    assert options.config is not None and not options.config.has_reward_spec
    assert options.config.env.id == "controlgym/Wave-v0"
    with pytest.raises(SystemExit):
        parse_arguments(["train", "--env-id", "CartPole-v1"])  # a semantic run needs its spec
    config = yaml.safe_load((ROOT / "configs" / "pendulum.yaml").read_text()) | {"label": "my words"}
    (tmp_path / "mine.yaml").write_text(yaml.safe_dump(config))
    args = parse_arguments(["train", "--env-id", "Pendulum-v1", "--spec", str(tmp_path / "mine.yaml")])
    assert train_options(args).config.label == "my words"


def test_normalize_saves_its_statistics_and_every_loaded_policy_applies_them(tmp_path: Path) -> None:
    args = ["train", "--env-id", "MountainCarContinuous-v0", "--reward", "physical", "--local", "--timesteps", "64"]
    options = train_options(parse_arguments([*args, "--runs", str(tmp_path), "--no-progress"]))
    assert options.config.ppo.normalize  # RL-Zoo's
    gc.collect()  # what earlier tests in this worker left unclosed is theirs: collected before the recording starts
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ResourceWarning)
        run = train(options)
        gc.collect()
    assert not [w for w in caught if issubclass(w.category, ResourceWarning)]  # progress.csv is closed
    assert (run / STATISTICS_FILE).exists()
    policy = load_policy(run / "model.zip")
    assert isinstance(policy, NormalizedPolicy)
    obs = np.array([-0.5, 0.01], dtype=np.float32)
    normalized = policy.normalizer.normalize_obs(obs)
    assert not np.allclose(normalized, obs)
    np.testing.assert_array_equal(
        policy.predict(obs, deterministic=True)[0], policy.model.predict(normalized, deterministic=True)[0]
    )
    result = evaluate(run, episodes=2)
    assert result["semantic_return_mean"] is None and result["kendall_tau_mean"] is None  # no semantic reward
    assert set(result["baselines"]) == {"zero", "random"}
    zero_return = 0.0  # MountainCarContinuous: -0.1 a^2 a step, no flag reached without pushing
    assert result["baselines"]["zero"] == zero_return and result["baselines"]["random"] < 0


def test_the_baselines_are_the_zero_and_random_actions_returns_on_the_first_seeds(tmp_path: Path) -> None:
    from linguafluid.trainer.evaluate import baseline_returns

    env = gym.make("Pendulum-v1")
    got = baseline_returns(env, 100, 3)
    expected_zero = []
    for k in range(3):
        env.reset(seed=100 + k)
        expected_zero.append(sum(env.step(np.zeros(1, np.float32))[1] for _ in range(200)))
    env.action_space.seed(100)
    expected_random = []
    for k in range(3):
        env.reset(seed=100 + k)
        expected_random.append(sum(env.step(env.action_space.sample())[1] for _ in range(200)))
    assert got == {"zero": pytest.approx(np.mean(expected_zero)), "random": pytest.approx(np.mean(expected_random))}
    assert BASELINE_EPISODES == 20
    discrete = baseline_returns(gym.make("CartPole-v1"), 0, 2)
    assert set(discrete) == {"random"}  # no zero action in a Discrete space
