"""A controlgym id's step, side by side in one run (rounds alternate, one BLAS thread everywhere):

- controlgym's own class stepped directly, and our id's env (`ControlgymPDEEnv`: the same class inside, the
  observation after the step, its float32 conversions): the adapter's cost, target within 10%;
- the id served by a worker over Zenoh (`RemoteVecEnv.step`, 1 env, the worker listening and the trainer
  connecting, as the tests run them), against the same env stepped in-process as `train --local` steps it
  (`LocalVecEnv`) plus the wire: what a worker adds to a step of the same length that touches nothing
  (`Bench/Busy-v0`, bench/_busy_env.py: a busy wait as long as the id's in-process step, the same spaces and info
  keys), its remote step less its in-process one. A step of nothing pays less (`--wire zero`): a trainer that
  waits longer for its reply is woken from a deeper wait, about 0.1 ms on these VMs whatever the env.

    python bench/controlgym_step.py [--ids Burgers,KuramotoSivashinsky] [--steps 300] [--rounds 3] [--wire zero]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import latency_ms, save_results

HERE = Path(__file__).resolve().parent  # on the wire worker's path too: it imports _busy_env

WIRE_ENV = "Bench/Busy-v0"  # bench/_busy_env.py


def timed(step, count: int) -> list[float]:
    trips = []
    for _ in range(count):
        tick = time.perf_counter()
        step()
        trips.append(time.perf_counter() - tick)
    return trips


def in_process(name: str, steps: int) -> dict[str, list[float]]:
    import gymnasium as gym
    import linguafluid  # noqa: F401
    from linguafluid.sim.envs.controlgym_pde import DEFAULT_SIZES, PDE_ENVS, import_controlgym

    ours = gym.make(f"controlgym/{name}-v0", n_steps=10**9).unwrapped
    theirs = import_controlgym().make(PDE_ENVS[name], n_steps=10**9, action_limit=1.0, **DEFAULT_SIZES[name])
    ours.reset(seed=0)
    theirs.reset(seed=0)
    action32, action64 = np.full(8, 0.1, np.float32), np.full(8, 0.1)
    timed(lambda: ours.step(action32), 20)
    timed(lambda: theirs.step(action64), 20)
    return {
        "controlgym's class": timed(lambda: theirs.step(action64), steps),
        "our id": timed(lambda: ours.step(action32), steps),
    }


def remote_and_local(
    env_id: str, steps: int, worker: str, make_kwargs: dict | None = None
) -> tuple[list[float], list[float]]:
    """`RemoteVecEnv.step` on the worker at `worker`, and `LocalVecEnv.step` on the same env in this process."""
    from linguafluid.sim.batch import EnvBatch
    from linguafluid.sim.tasks import task_for
    from linguafluid.trainer.vecenvs.in_process import LocalVecEnv
    from linguafluid.trainer.vecenvs.remote import RemoteVecEnv

    task = task_for(env_id=env_id, imports=["_busy_env"] if env_id == WIRE_ENV else [])
    kwargs = make_kwargs or {}
    remote = RemoteVecEnv(task.name, connect=[worker], timeout=10.0, env_id=env_id, make_kwargs=kwargs)
    local = LocalVecEnv(EnvBatch(task.make_vec(1, **kwargs)))
    action = np.zeros((1, *remote.action_space.shape), np.float32) + 0.1
    for venv in (remote, local):
        venv.reset()
        timed(lambda venv=venv: venv.step(action), 20)
    trips = timed(lambda: remote.step(action), steps), timed(lambda: local.step(action), steps)
    for venv in (remote, local):
        venv.close()
    return trips


def start_worker(env_id: str, *flags: str) -> tuple[subprocess.Popen[bytes], str]:
    from linguafluid.local import free_port

    endpoint = f"tcp/127.0.0.1:{free_port()}"
    command = [sys.executable, "-m", "linguafluid.sim", "--env-id", env_id, "--envs", "1", "--listen", endpoint]
    environment = {**os.environ, "PYTHONPATH": os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")])}
    process = subprocess.Popen([*command, *flags, "--frame-fps", "0"], stderr=subprocess.DEVNULL, env=environment)
    return process, endpoint


def main() -> None:
    from linguafluid.sim.envs.controlgym_pde import limit_blas_threads

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ids", default="Burgers,KuramotoSivashinsky,Wave")
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--wire", choices=("same-length", "zero"), default="same-length", help="the wire's step")
    parser.add_argument("--json", type=Path, default=Path("bench/results/controlgym_step.json"))
    args = parser.parse_args()
    limit_blas_threads()
    results: dict[str, dict[str, float]] = {}
    for name in args.ids.split(","):
        env_id = f"controlgym/{name}-v0"
        step_ms = 0.0 if args.wire == "zero" else latency_ms(in_process(name, args.steps)["our id"])["p50_ms"]
        wire_kwargs = {"step_ms": round(step_ms, 3)}
        worker, endpoint = start_worker(env_id)
        wire_worker, wire_endpoint = start_worker(WIRE_ENV, "--import", "_busy_env", "--env", f"step_ms={step_ms:.3f}")
        try:
            trips: dict[str, list[float]] = {}
            for _ in range(args.rounds):  # alternating rounds: each kind sees the same machine
                rounds = dict(in_process(name, args.steps))
                rounds["worker"], rounds["in-process"] = remote_and_local(env_id, args.steps, endpoint)
                rounds["wire worker"], rounds["wire in-process"] = remote_and_local(
                    WIRE_ENV, args.steps, wire_endpoint, wire_kwargs
                )
                for kind, values in rounds.items():
                    trips.setdefault(kind, []).extend(values)
        finally:
            for process in (worker, wire_worker):
                process.kill()
                process.wait()
        p50 = {kind: latency_ms(values)["p50_ms"] for kind, values in trips.items()}
        wire = p50["wire worker"] - p50["wire in-process"]
        ratio = p50["our id"] / p50["controlgym's class"]
        wire_ratio = p50["worker"] / (p50["in-process"] + wire)
        print(f"{env_id}, p50 ms: " + ", ".join(f"{k} {v:.3f}" for k, v in p50.items()))
        print(f"  our id / controlgym's class: {ratio:.3f} (target <= 1.10)")
        print(
            f"  worker / (in-process + wire {wire:.3f} ms at a {step_ms:.2f} ms step): {wire_ratio:.3f} (target <= 1.0)"
        )
        results[name] = {
            **{f"{k} p50 ms": v for k, v in p50.items()},
            "adapter ratio": ratio,
            "wire ratio": wire_ratio,
        }
    save_results(args.json, steps=args.steps, rounds=args.rounds, results=results)


if __name__ == "__main__":
    main()
