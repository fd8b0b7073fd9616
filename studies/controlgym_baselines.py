"""Baselines on controlgym's PDE ids (`controlgym/<Name>-v0`): zero action, random action, controlgym's own LQR
where it has one (its linear envs), and physical-reward PPO (SB3, the paper's settings, with RL-Zoo's
VecNormalize of observations and rewards: controlgym's rewards are tens a step), each on the same unseen seeds.

One process per (id, seed); each writes <out>/<Name>__seed<k>/{result.json, model.zip, vecnormalize.pkl} (out:
docs/results/controlgym-baselines, or --out); `--table` gathers them into <out>/table.md. Returns are the env's own
(controlgym's reward).

    python -m studies.controlgym_baselines --ids Burgers,Wave --seeds 0 1 --timesteps 40000 --processes 2
    python -m studies.controlgym_baselines --timesteps 100000 --out docs/results/controlgym-baselines/100k
    python -m studies.controlgym_baselines --table [--out DIR]
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "results" / "controlgym-baselines"
EVAL_SEEDS = range(10_000, 10_010)
LINEAR = ("ConvectionDiffusionReaction", "Schrodinger", "Wave")  # the ids controlgym's LQR applies to


def episode_return(env: Any, act: Any, seed: int) -> float:
    obs, _ = env.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(act(obs))
        total += float(reward)
        done = terminated or truncated
    return total


def lqr_policy(env: Any) -> Any:
    """controlgym's LQR on the full state (its own controller), clipped to the box; None where it finds no gain."""
    from linguafluid.sim.envs.controlgym_pde import import_controlgym

    controller = import_controlgym().controllers.LQR(env.unwrapped.pde)
    if controller.gain_lqr is None:
        return None
    low, high = env.action_space.low, env.action_space.high
    return lambda obs: np.clip(controller.select_action(env.unwrapped.state), low, high).astype(np.float32)


def run_case(name: str, seed: int, timesteps: int, out: Path = OUT) -> dict[str, Any]:
    import gymnasium as gym
    import linguafluid  # noqa: F401  (registers the ids)
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    torch.set_num_threads(1)
    env_id = f"controlgym/{name}-v0"
    env = gym.make(env_id)
    rng = np.random.default_rng(seed)
    low, high = env.action_space.low, env.action_space.high
    result: dict[str, Any] = {"env_id": env_id, "seed": seed, "eval_seeds": [EVAL_SEEDS[0], EVAL_SEEDS[-1]]}
    result["zero"] = [episode_return(env, lambda obs: np.zeros_like(low), s) for s in EVAL_SEEDS]
    result["random"] = [
        episode_return(env, lambda obs: rng.uniform(low, high).astype(np.float32), s) for s in EVAL_SEEDS
    ]
    lqr = lqr_policy(env) if name in LINEAR else None
    result["lqr"] = [episode_return(env, lqr, s) for s in EVAL_SEEDS] if lqr is not None else None

    started = time.perf_counter()
    venv = VecNormalize(make_vec_env(env_id, n_envs=1, seed=seed), norm_obs=True, norm_reward=True)
    model = PPO("MlpPolicy", venv, seed=seed, ent_coef=0.01, device="cpu", verbose=0)
    model.learn(total_timesteps=timesteps)
    result["train_s"] = time.perf_counter() - started
    result["timesteps"] = timesteps
    venv.training = False
    out = out / f"{name}__seed{seed}"
    out.mkdir(parents=True, exist_ok=True)
    model.save(out / "model.zip")
    venv.save(out / "vecnormalize.pkl")

    def act(obs: np.ndarray) -> np.ndarray:
        return model.predict(venv.normalize_obs(obs), deterministic=True)[0]

    result["ppo"] = [episode_return(env, act, s) for s in EVAL_SEEDS]
    (out / "result.json").write_text(json.dumps(result, indent=1) + "\n")
    print(
        f"{env_id} seed {seed}: ppo {np.mean(result['ppo']):.1f} zero {np.mean(result['zero']):.1f} "
        f"random {np.mean(result['random']):.1f} in {result['train_s']:.0f} s",
        flush=True,
    )
    return result


def _cell(values: list[list[float]] | None) -> str:
    if not values or any(v is None for v in values):
        return "-"
    means = [float(np.mean(v)) for v in values]
    spread = f" ± {np.std(means):.1f}" if len(means) > 1 else ""
    return f"{np.mean(means):.1f}{spread}"


def table(out: Path = OUT) -> str:
    rows = [
        "| id | physical PPO | zero action | random action | LQR (controlgym's) | seeds | steps | train s/seed |",
        "|---|---|---|---|---|---|---|---|",
    ]
    results: dict[str, list[dict[str, Any]]] = {}
    for path in sorted(out.glob("*/result.json")):
        record = json.loads(path.read_text())
        results.setdefault(record["env_id"], []).append(record)
    for env_id, runs in sorted(results.items()):
        rows.append(
            f"| {env_id} | {_cell([r['ppo'] for r in runs])} | {_cell([r['zero'] for r in runs])} | "
            f"{_cell([r['random'] for r in runs])} | {_cell([r['lqr'] for r in runs] if runs[0]['lqr'] else None)} "
            f"| {len(runs)} | {runs[0]['timesteps']:,} | {np.mean([r['train_s'] for r in runs]):.0f} |"
        )
    text = "\n".join(rows) + "\n"
    (out / "table.md").write_text(text)
    return text


def main() -> None:
    from linguafluid.sim.envs.controlgym_pde import PDE_ENVS

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ids", default=",".join(PDE_ENVS), help="names, comma-separated (default: all ten)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    parser.add_argument("--timesteps", type=int, default=40_000)
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--out", type=Path, default=OUT, help="the results' folder (default: %(default)s)")
    parser.add_argument("--table", action="store_true", help="only gather the results into table.md")
    args = parser.parse_args()
    if not args.table:
        cases = [(name, seed) for name in args.ids.split(",") for seed in args.seeds]
        with ProcessPoolExecutor(args.processes) as pool:
            for future in [pool.submit(run_case, name, seed, args.timesteps, args.out) for name, seed in cases]:
                future.result()
    print(table(args.out))


if __name__ == "__main__":
    main()
