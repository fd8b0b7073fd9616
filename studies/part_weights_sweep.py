"""What do a weighted spec's weights do to training? One weighted config (`reward_parts:`, as `prompts propose`
writes it) trained at several weightings of the same parts, at one budget on the given seeds, each evaluated on
`evaluate`'s unseen seeds (10,000 and up): the weights a fit chose against the ones it did not.

Writes <out>/sweep.json (each weighting's returns, mean effort and energy where the env's info carries them, and
run folders), sweep.png, table.md, and the run folders below <out>.

    python -m studies.part_weights_sweep --config prompts/burgers/configs/rank-02.yaml \
        --weights 0.9456,0.05435 --weights 0.5,0.5 --budget 49152 --seeds 0 1 --out docs/results/part-weights/X
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml

from studies.ranking_check import below


def weighted_config(config: dict, weights: list[float], label: str) -> dict:
    """`config` with its parts' weights replaced, in the order its `reward_parts` lists them."""
    parts = config.get("reward_parts")
    if not parts or len(parts) != len(weights):
        raise SystemExit(f"the config has {len(parts or [])} reward_parts; {len(weights)} weights were given")
    return {**config, "label": label, "reward_parts": [{**p, "weight": w} for p, w in zip(parts, weights, strict=True)]}


def run_folder(runs: Path, before: set[Path]) -> Path:
    made = [path for path in runs.iterdir() if path.is_dir() and path not in before]
    if len(made) != 1:
        raise SystemExit(f"expected one new run folder in {runs}, found {len(made)}")
    return made[0]


def linguafluid(*args: str) -> None:
    subprocess.run([sys.executable, "-m", "linguafluid.trainer", *args], check=True)


def info_means(run: Path, episodes: int = 10) -> dict[str, float]:
    """The policy's mean of each number its env's info carries (a PDE's energy and effort), over `episodes`
    deterministic episodes on `evaluate`'s first unseen seeds: what the return is made of."""
    from linguafluid.trainer.config import load_config
    from linguafluid.trainer.envs import make_env
    from linguafluid.trainer.evaluate import load_policy, rollout

    env = make_env(load_config(run / "config.yaml"))
    model = load_policy(run / "model.zip")
    sums: dict[str, list[float]] = {}
    for seed in range(10_000, 10_000 + episodes):
        for info in rollout(model, env, seed).info:
            for key, value in info.items():
                if isinstance(value, int | float) and not isinstance(value, bool):
                    sums.setdefault(key, []).append(float(value))
    env.close()
    return {key: float(np.mean(values)) for key, values in sums.items()}


def plot(record: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6, 4))
    for place, entry in enumerate(record["weightings"]):
        axes.scatter([place] * len(entry["returns"]), entry["returns"], color="tab:blue")
        axes.errorbar([place], [entry["return_mean"]], fmt="_", color="black", markersize=20)
    axes.set_xticks(range(len(record["weightings"])), [e["name"] for e in record["weightings"]], rotation=20)
    axes.set_ylabel(f"return after {record['budget']:,} steps (unseen seeds)")
    axes.set_title(f"{record['env_id']}: one set of parts, several weightings")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--config", type=Path, required=True, help="a config with reward_parts")
    parser.add_argument("--weights", action="append", required=True, help="comma-separated, one per part")
    parser.add_argument("--budget", type=int, default=49152)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    base = yaml.safe_load(args.config.read_text())
    names = [part["template"]["format"].split(" is ")[0].removeprefix("The ") for part in base["reward_parts"]]
    args.out.mkdir(parents=True, exist_ok=True)
    runs = args.out / "runs"
    runs.mkdir(exist_ok=True)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    record: dict = {"env_id": base["env"]["id"], "budget": args.budget, "seeds": args.seeds, "weightings": []}
    for text in args.weights:
        weights = [float(w) for w in text.split(",")]
        name = ", ".join(f"{n} {w:g}" for n, w in zip(names, weights, strict=True))
        path = args.out / f"config-{'-'.join(f'{w:g}' for w in weights)}.yaml"
        path.write_text(yaml.safe_dump(weighted_config(base, weights, f"weights {name}"), sort_keys=False))
        entry: dict = {"name": name, "weights": weights, "config": path.name, "runs": [], "returns": []}
        for seed in args.seeds:
            before = set(runs.iterdir())
            linguafluid("train", "--config", str(path), "--local", "--seed", str(seed), "--timesteps",
                        str(args.budget), "--threads", "1", "--runs", str(runs), "--no-progress")  # fmt: skip
            run = run_folder(runs, before)
            linguafluid("evaluate", str(run), "--episodes", str(args.episodes))
            run = below(run, args.out)
            evaluation = json.loads((run / "eval.json").read_text())
            entry["runs"].append(run.name)
            entry["returns"].append(evaluation["physical_return_mean"])
            entry.setdefault("info_means", []).append(info_means(run))
            print(f"{name} · seed {seed} · return {entry['returns'][-1]:.1f} · {entry['info_means'][-1]}", flush=True)
        entry["return_mean"] = float(np.mean(entry["returns"]))
        record["weightings"].append(entry)
    runs.rmdir()
    (args.out / "sweep.json").write_text(json.dumps(record, indent=2) + "\n")
    plot(record, args.out / "sweep.png")
    keys = sorted({key for entry in record["weightings"] for means in entry["info_means"] for key in means})
    lines = [
        "| weights | returns (unseen seeds) | mean | " + " | ".join(f"mean {key}" for key in keys) + " |",
        "|---|---|---|" + "---|" * len(keys),
    ]
    for entry in record["weightings"]:
        returns = ", ".join(f"{r:.1f}" for r in entry["returns"])
        means = [np.mean([m.get(key, np.nan) for m in entry["info_means"]]) for key in keys]
        lines.append(
            f"| {entry['name']} | {returns} | {entry['return_mean']:.1f} | "
            + " | ".join(f"{m:.4f}" for m in means)
            + " |"
        )
    (args.out / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
