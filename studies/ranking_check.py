"""Does the order `prompts propose --refine` ends with predict training? Candidates spanning the order (its first,
its last and evenly between) are trained anew at one budget, on a seed the refinement did not train with, and
evaluated on `evaluate`'s unseen seeds (10,000 and up, which the refinement's fitness did not use either); Kendall
tau between the order and the trained returns is the answer.

Writes <out>/ranking.json (`env_id`, `order`: every spec id, best first; `checked`: the trained candidates with
their place in the order, return and run folder; tau and its p-value), ranking.png, and the run folders below
<out>.
The trials run on the refinement's engine (`linguafluid.trainer.prompts.trials`), `--parallel` processes.

    python -m studies.ranking_check --refined prompts/acrobot --out docs/results/ranking/Acrobot-v1 \
        --budget 200000 --count 8 --parallel 2 --embedder http://127.0.0.1:8100
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

import numpy as np


def spanning(size: int, count: int) -> list[int]:
    """`count` places of an order of `size`, first and last included, evenly between (all where fewer)."""
    return sorted({int(i) for i in np.linspace(0, size - 1, min(count, size)).round()})


def below(run: Path, out: Path) -> Path:
    """A trained run folder moved from the trials' runs/ (a name git ignores) to directly below `out`, without its
    per-update log (progress.csv: megabytes for MountainCar's 8-step rollouts) or TensorBoard events."""
    target = out / run.name
    if run.resolve() != target.resolve() and run.exists():
        shutil.move(str(run), str(target))
    for noise in [target / "progress.csv", *target.glob("events.out.tfevents.*"), target / "checkpoints"]:
        if noise.is_dir():
            shutil.rmtree(noise)
        else:
            noise.unlink(missing_ok=True)
    return target


def plot_order_against_training(record: dict, path: Path) -> None:
    """Each checked candidate's trained return against its place in the order, with tau in the title."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6, 4))
    for by, colour in (("training", "tab:blue"), ("proxy", "tab:gray")):
        shown = [c for c in record["checked"] if c["ordered_by"] == by]
        axes.errorbar(
            [c["place"] for c in shown], [c["return_mean"] for c in shown], yerr=[c["return_std"] for c in shown],
            fmt="o", color=colour, capsize=3, label=f"ordered by {by}",
        )  # fmt: skip
    axes.set_xlabel("place in the order (1: best)")
    axes.set_ylabel(f"return after {record['budget']:,} steps (seed {record['seed']})")
    axes.set_title(f"{record['env_id']}: Kendall tau {record['kendall_tau']:.2f} (p {record['p_value']:.2f})")
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--refined", type=Path, required=True, help="a `prompts propose --refine` output folder")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--budget", type=int, required=True, help="training steps of every checked candidate")
    parser.add_argument("--count", type=int, default=8)
    parser.add_argument("--seed", type=int, default=1, help="the training seed (the refinement trains seed 0)")
    parser.add_argument("--episodes", type=int, default=None, help="evaluation episodes (default: the config's)")
    parser.add_argument("--parallel", type=int, default=2)
    parser.add_argument("--embedder", default=None)
    args = parser.parse_args()

    from linguafluid.trainer.evaluate import evaluate
    from linguafluid.trainer.prompts.trials import RefineSettings, open_storage, round_study, run_round_trials
    from scipy.stats import kendalltau

    refined = json.loads((args.refined / "refine.json").read_text())
    order = refined["order"]
    places = spanning(len(order), args.count)
    configs = args.out / "configs"
    configs.mkdir(parents=True, exist_ok=True)
    for rank, place in enumerate(places, start=1):  # rank-NN: the NN-th checked candidate, in the order's order
        entry = order[place]
        source = args.refined / f"round-{entry['round']}" / "configs" / f"rank-{entry['rank']:02d}.yaml"
        shutil.copyfile(source, configs / f"rank-{rank:02d}.yaml")
    settings = RefineSettings(
        rounds=1, budget=args.budget, rungs=1, keep=len(places), parallel=args.parallel, seed=args.seed
    )
    storage = str(args.out / "trials.journal")
    study = round_study(open_storage(storage), 0, settings)
    if "queued" not in study.user_attrs:
        for rank in range(1, len(places) + 1):
            study.enqueue_trial({"rank": rank})
        study.set_user_attr("queued", list(range(1, len(places) + 1)))
    run_round_trials(storage, 0, args.out, settings, args.embedder)
    checked = []
    for trial in sorted(study.get_trials(), key=lambda t: t.params.get("rank", 0)):
        if trial.state.name != "COMPLETE":
            continue
        rank = trial.params["rank"]
        run = below(Path(trial.user_attrs["run"]), args.out)
        result = evaluate(run, episodes=args.episodes, embedder_url=args.embedder)  # evaluate's seeds: 10,000 and up
        entry = order[places[rank - 1]]
        checked.append(
            {
                "place": places[rank - 1] + 1,
                "spec_id": entry["spec_id"],
                "name": entry["name"],
                "ordered_by": entry["by"],
                "return_mean": result["physical_return_mean"],
                "return_std": result["physical_return_std"],
                "success_share": float(np.mean(result["terminated"])),
                "run": str(run.relative_to(args.out)),
            }
        )
    metric = "return_mean"  # the refinement's fitness: the env's own return (success share beside it)
    tau, p_value = kendalltau([-c["place"] for c in checked], [c[metric] for c in checked])
    record = {
        "env_id": refined["env_id"],
        "order": [entry["spec_id"] for entry in order],
        "metric": metric,
        "budget": args.budget,
        "seed": args.seed,
        "kendall_tau": float(tau),
        "p_value": float(p_value),
        "checked": checked,
    }
    (args.out / "ranking.json").write_text(json.dumps(record, indent=2) + "\n")
    plot_order_against_training(record, args.out / "ranking.png")
    (args.out / "trials.journal").unlink(missing_ok=True)  # the engine's state: the record above is the result
    print(json.dumps({k: record[k] for k in ("env_id", "metric", "budget", "kendall_tau", "p_value")}))
    for c in checked:
        print(f"  place {c['place']:>2} ({c['ordered_by']}): {c[metric]:.3f}  {c['name']}")


if __name__ == "__main__":
    main()
