"""The light install, as another project gets it: `pip install linguafluid gymnasium` into a bare venv brings
neither torch nor Stable-Baselines3, and the client and its wrappers work there against the real service."""

from __future__ import annotations

import subprocess
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

USE = """
import importlib.util, sys
import gymnasium as gym
from linguafluid.client import RewardClient, SemanticReward
for heavy in ("torch", "stable_baselines3", "sentence_transformers", "zenoh"):
    assert importlib.util.find_spec(heavy) is None, heavy + " is installed"
env = SemanticReward(gym.make("Pendulum-v1"), sys.argv[2], url=sys.argv[1])
env.reset(seed=0)
obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
assert -1.0 <= reward <= 1.0 and info["description"].startswith("The pendulum is")
print("ok", env.spec_id, reward, info["physical_reward"])
"""


@pytest.mark.timeout(600)
def test_a_bare_venv_gets_the_client_without_torch_or_sb3(tmp_path: Path, embedder_url: str) -> None:
    venv.create(tmp_path / "venv", with_pip=True)
    python = tmp_path / "venv" / "bin" / "python"
    install = [str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", str(ROOT), "gymnasium"]
    done = subprocess.run(install, capture_output=True, text=True, timeout=540)
    assert done.returncode == 0, done.stderr[-2000:]
    used = subprocess.run(
        [str(python), "-c", USE, embedder_url, str(ROOT / "configs" / "pendulum.yaml")],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=tmp_path,  # not the checkout: the installed package, not the source tree
    )
    assert used.returncode == 0, used.stderr[-2000:]
    assert used.stdout.startswith("ok rs-")
