"""What each part of the project needs, checked in a fresh interpreter where the heavy packages cannot be imported:
the reward spec and the client stay light, the embedder needs nothing of RL (no SB3, no gymnasium), the dashboard
and the bus nothing of the simulation, and a worker draws no plots (no matplotlib)."""

from __future__ import annotations

import subprocess
import sys

import pytest

HEAVY = ("torch", "stable_baselines3", "gymnasium", "sentence_transformers", "zenoh")
HEAVY_BUT_ZENOH = tuple(name for name in HEAVY if name != "zenoh")
HEAVY_BUT_GYMNASIUM = tuple(name for name in HEAVY if name != "gymnasium")
# the simulation stack, which the dashboard installs without (its extra takes the bus, not the sim)
SIMULATION = ("numba", "scipy", "matplotlib", "mujoco", "pygame", "linguafluid.sim")

BLOCKED_IMPORT = """
import importlib.abc, sys
blocked = {blocked!r}
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in blocked or any(name.startswith(b + ".") or name == b for b in blocked):
            raise ImportError(name + " is blocked")
sys.meta_path.insert(0, Block())
import {module}
print(" ".join(name for name in blocked if name in sys.modules))
"""


@pytest.mark.parametrize(
    ("module", "blocked"),
    [
        ("linguafluid.spec", HEAVY),
        ("linguafluid.client", HEAVY),
        # the light install (`pip install linguafluid gymnasium`): importing it registers every task's ids, which
        # reads the task records, and none of them may need what that install lacks
        ("linguafluid.client.wrappers", (*HEAVY_BUT_GYMNASIUM, "PIL", "numba", "scipy", "matplotlib", "pygame")),
        ("linguafluid.embedder.app", ("stable_baselines3", "gymnasium", "zenoh")),
        ("linguafluid.dashboard.app", (*HEAVY_BUT_ZENOH, *SIMULATION, "linguafluid.trainer")),
        ("linguafluid.dashboard.__main__", (*HEAVY_BUT_ZENOH, *SIMULATION, "linguafluid.trainer")),
        ("linguafluid.bus.session", (*HEAVY_BUT_ZENOH, *SIMULATION)),
        ("linguafluid.sim.__main__", ("torch", "stable_baselines3", "sentence_transformers", "matplotlib", "fastapi")),
        ("linguafluid.trainer.vecenvs.remote", ("sentence_transformers", "fastapi", "matplotlib")),
    ],
)
def test_a_module_imports_without_what_it_does_not_need(module: str, blocked: tuple[str, ...]) -> None:
    code = BLOCKED_IMPORT.format(blocked=blocked, module=module)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-1500:]
    assert done.stdout.strip() == ""


def test_the_documented_import_path_of_the_remote_vecenv_holds() -> None:
    """docs/simulation.md gives users `linguafluid.trainer.remote.RemoteVecEnv`: the one re-export module keeps it."""
    from linguafluid.trainer import remote
    from linguafluid.trainer.vecenvs import remote as vecenvs_remote

    assert remote.RemoteVecEnv is vecenvs_remote.RemoteVecEnv and remote.WorkerError is vecenvs_remote.WorkerError
