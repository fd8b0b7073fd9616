"""`prompts propose --policy RUN`: a trained policy's states join the random and held-random rollouts, an equal
share each, so words are placed and judged where a controller goes too (issue 55's first evidence). A committed
swing-up policy of the pendulum, the real MiniLM model over real HTTP."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from linguafluid.client import RewardClient
from linguafluid.spec.quantities import Quantity
from linguafluid.trainer.config import ConfigError, load_config
from linguafluid.trainer.prompts.proposal_files import report_markdown
from linguafluid.trainer.prompts.propose import propose
from linguafluid.trainer.prompts.sampling import collect_states, rollout_states

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results"
SWING_UP = RESULTS / "pendulum__physical__0__20261213-091336"  # PPO on the env's own reward: holds it upright
UPRIGHT = [Quantity(name="height", expression="obs[0]", target=1.0)]


def _upright_share(observations: np.ndarray) -> float:
    return float(np.mean(observations[:, 0] > 0.95))


def test_the_trained_policy_goes_where_random_play_does_not() -> None:
    """The positive control: the committed policy's states are mostly upright, random play's almost never."""
    trained = collect_states(load_config(SWING_UP / "config.yaml"), 400, policies=(), run=SWING_UP)
    import gymnasium as gym

    played = rollout_states(lambda: gym.make("Pendulum-v1"), 400, policies=("random", "held"))
    assert _upright_share(np.array([s.obs for s in trained])) > 0.5
    assert _upright_share(np.array([s.obs for s in played])) < 0.1


def test_a_trained_policys_states_join_the_rollouts(embedder_url: str) -> None:
    goal = "The pendulum is upright and still"
    with RewardClient(embedder_url, timeout_s=600) as client:
        plain = propose("Pendulum-v1", goal, UPRIGHT, client=client, rollout_steps=1500, states=300)
        guided = propose(
            "Pendulum-v1", goal, UPRIGHT, client=client, rollout_steps=1500, states=300, policies=[SWING_UP]
        )
    assert plain.state_sources == {"random": 750, "held": 750}
    assert guided.state_sources == {"random": 500, "held": 500, "trained": 500}
    assert guided.rollout_steps == 1500 and guided.ranked
    assert "500 by a trained policy" in report_markdown(guided)


def test_a_policy_that_is_not_a_run_of_this_env_is_one_line(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="not a run folder"):
        propose("Pendulum-v1", "upright", UPRIGHT, client=None, policies=[tmp_path])  # type: ignore[arg-type]
    acrobot = next(RESULTS.glob("Acrobot-v1__physical__*"))
    with pytest.raises(ConfigError, match="a policy of Acrobot-v1, not of Pendulum-v1"):
        propose("Pendulum-v1", "upright", UPRIGHT, client=None, policies=[acrobot])  # type: ignore[arg-type]
