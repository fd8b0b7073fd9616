"""Whether a semantic reward ranks whole episodes of `LinguaFluid/CylinderWake-v2` as the physical return does.

A trained semantic policy that stays below the best constant action can fall short in two ways: its reward may
rank that constant no higher than the policy (the reward's fault; a better template is the fix), or rank it
higher (PPO did not find its own reward's optimum). This scores, under each reward spec, the open-loop cases of
docs/results/cylinder-v2-open-loop/results.json (their C_P series; no flow is re-run) and one deterministic
episode of each trained run's model.zip from each warm-up, all through the embedder's reward-spec routes
(`POST /v1/specs`, `POST /v1/specs/{id}/rewards`), as another project would.

Per spec and warm-up: each episode's semantic return beside its physical one, Kendall tau and Spearman rho between
the two over the episodes, and where the semantic policy trained on that spec stands in its own reward's ranking.
Writes docs/results/cylinder-v2-episode-ranking/{results.json, table.md, returns.png, <run>__xi0-<xi0>.png}.

    python -m studies.cylinder_episode_ranking --embedder http://127.0.0.1:8100
    python -m studies.cylinder_episode_ranking --runs docs/results/cylinder__*__0__2026121* --xi0 0
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from linguafluid.trainer.records import EvalRecord, RunRecord

from bench._results import save_results
from studies.cylinder_open_loop import RESULTS, recorded_cases

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "results" / "cylinder-v2-episode-ranking"
ENV_ID = "LinguaFluid/CylinderWake-v2"
SPECS = {
    "default": ROOT / "configs" / "candidates" / "cylinder-v2.yaml",
    "paper's template": ROOT / "configs" / "candidates" / "cylinder-v2-paper.yaml",
}


def finished_v2_runs() -> list[Path]:
    """The committed cylinder runs on v2 that have a model.zip."""
    from linguafluid.trainer.compare import env_id

    runs = []
    for config in sorted((ROOT / "docs" / "results").glob("cylinder__*__*__*/config.yaml")):
        if env_id(config) == ENV_ID and (config.parent / "model.zip").exists():
            runs.append(config.parent)
    return runs


def open_loop_episodes(xi0: float) -> list[dict]:
    if not RESULTS.exists():
        raise SystemExit(f"{RESULTS}: no open-loop study to rank against (run studies/cylinder_open_loop.py)")
    cases = recorded_cases(xi0)
    return [{"name": f"xi {c['case']}", "kind": "open loop", "C_P": c["C_P"], "physical": c["return"]} for c in cases]


def policy_episode(run: Path, xi0: float) -> dict:
    """One deterministic episode of the run's model.zip from the warm-up xi0."""
    from studies.drag_scores import score_policy

    scores, trace = score_policy(run, run / "model.zip", xi0)
    meta = RunRecord.read(run)
    return {
        "name": f"{meta.reward} PPO, seed {meta.seed}",
        "kind": "policy",
        "run": run.name,
        "path": str(run.resolve().relative_to(ROOT)) if run.resolve().is_relative_to(ROOT) else str(run.resolve()),
        "reward": meta.reward,
        "C_P": [float(info["C_P"]) for info in trace.info],
        "xi": [float(np.ravel(a)[0]) for a in trace.action],
        "physical": scores["return"],
    }


def reads_only_cp(spec) -> bool:
    """Whether a spec's sentence depends on info["C_P"] alone: the open-loop cases recorded nothing else."""
    return all("obs" not in source and 'info["C_P"]' in source for source in spec.template.quantities.values())


def cp_series_rewards(client, spec_id: str, cp: list[float]) -> np.ndarray:
    """Per-step rewards of a C_P series under a spec that reads info["C_P"] alone (`reads_only_cp`)."""
    return client.score(spec_id, [[0.0]] * len(cp), [{"C_P": value} for value in cp]).rewards


def evaluated_semantic_return(run: Path, xi0: float) -> float | None:
    """The mean semantic return `linguafluid evaluate` recorded for the run from warm-up xi0, where it did."""
    for path in run.glob("eval*.json"):
        record = EvalRecord.read(path)
        if float(record.env_overrides.get("xi0", 0.0)) == xi0:
            return record.semantic_return_mean
    return None


def check_against_evaluation(run: Path, xi0: float, semantic_return: float) -> None:
    """The same deterministic episode scored by the trainer's reward path (`linguafluid evaluate`, eval*.json)
    must have the same semantic return as here through the spec routes."""
    recorded = evaluated_semantic_return(run, xi0)
    if recorded is not None and not np.isclose(semantic_return, recorded, rtol=1e-4):
        raise SystemExit(f"{run.name}: semantic return {semantic_return:.4f} here, {recorded:.4f} in its eval*.json")


def rank_of(value: float, others: list[float]) -> int:
    """1 + how many of `others` score strictly higher."""
    return 1 + sum(other > value for other in others)


def main() -> None:
    from linguafluid.client import RewardClient
    from linguafluid.spec import RewardSpec
    from linguafluid.spec.correlation import rank_correlations

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", nargs="*", type=Path, default=None, help="run folders (default: finished v2 runs)")
    parser.add_argument("--xi0", nargs="+", type=float, default=[0.0, 6.0], help="warm-ups")
    parser.add_argument("--embedder", default=None, help="embedder URL (default: $LF_EMBEDDER_URL)")
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args()
    runs = args.runs if args.runs is not None else finished_v2_runs()
    client = RewardClient(args.embedder)
    specs = {name: RewardSpec.from_file(path) for name, path in SPECS.items()}
    for name, spec in specs.items():
        if not reads_only_cp(spec):
            raise SystemExit(f"{SPECS[name]}: its template reads more than info['C_P'], which is all a case recorded")
    spec_ids = {name: client.register(spec) for name, spec in specs.items()}
    trained_on = {}  # run name -> spec name, for semantic runs on one of SPECS (a spec's id is its content hash)
    for run in runs:
        if RunRecord.read(run).reward == "semantic":
            run_spec = RewardSpec.from_file(run / "config.yaml").id
            trained_on[run.name] = next((name for name, spec in specs.items() if spec.id == run_spec), None)

    results, lines = [], []
    header = "| spec | xi0 | episode | physical return | semantic return | rank (physical) | rank (semantic) |"
    summary = [
        "| spec | xi0 | episodes | tau | rho | semantic-best episode | trained semantic policy, rank (semantic) |"
    ]
    summary.append("|---|---|---|---|---|---|---|")
    lines += [header, "|---|---|---|---|---|---|---|"]
    for xi0 in args.xi0:
        episodes = open_loop_episodes(xi0)
        for run in runs:
            print(f"rolling out {run.name} from xi0 = {xi0:g}", flush=True)
            episodes.append(policy_episode(run, xi0))
        physical = [e["physical"] for e in episodes]
        for spec_name, spec_id in spec_ids.items():
            semantic = [float(cp_series_rewards(client, spec_id, e["C_P"]).sum()) for e in episodes]
            tau, rho = rank_correlations(np.array(semantic), np.array(physical))
            own = []  # the semantic policies trained on this spec: checked against their evaluation, then ranked
            for episode, value in zip(episodes, semantic, strict=True):
                if trained_on.get(episode.get("run")) == spec_name:
                    check_against_evaluation(ROOT / episode["path"], xi0, value)
                    own.append((episode["name"], value))
            best = int(np.argmax(semantic))
            own_text = "; ".join(f"{name}: {s:.2f}, {rank_of(s, semantic)} of {len(semantic)}" for name, s in own)
            summary.append(
                f"| {spec_name} | {xi0:g} | {len(episodes)} | {tau:.2f} | {rho:.2f} | {episodes[best]['name']}: "
                f"{semantic[best]:.2f} (physical {physical[best]:.2f}) | {own_text or 'none trained'} |"
            )
            for episode, sem in sorted(zip(episodes, semantic, strict=True), key=lambda pair: -pair[0]["physical"]):
                lines.append(
                    f"| {spec_name} | {xi0:g} | {episode['name']} | {episode['physical']:.2f} | {sem:.2f} | "
                    f"{rank_of(episode['physical'], physical)} | {rank_of(sem, semantic)} |"
                )
            results.append(
                {
                    "spec": spec_name,
                    "spec_id": spec_id,
                    "xi0": xi0,
                    "tau": tau,
                    "rho": rho,
                    "episodes": [{**e, "semantic": s} for e, s in zip(episodes, semantic, strict=True)],
                }
            )
        print("\n".join(summary), flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "table.md").write_text("\n".join(summary) + "\n\n" + "\n".join(lines) + "\n")
    save_results(
        args.out / "results.json",
        env=ENV_ID,
        specs={n: str(p.relative_to(ROOT)) for n, p in SPECS.items()},
        trained_on=trained_on,
        results=results,
    )
    plot_returns(results, args.out / "returns.png")
    for item in results:
        plot_steps(client, spec_ids[item["spec"]], item, trained_on, args.out)
    print(f"wrote {args.out}/table.md, results.json and plots")


def plot_returns(results: list[dict], path: Path) -> None:
    """Semantic against physical return per spec and warm-up: open-loop cases as dots, policies as stars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    specs = sorted({r["spec"] for r in results}, key=[r["spec"] for r in results].index)
    warmups = sorted({r["xi0"] for r in results})
    figure, axes = plt.subplots(len(specs), len(warmups), figsize=(5.5 * len(warmups), 4.2 * len(specs)), squeeze=False)
    for item in results:
        axis = axes[specs.index(item["spec"]), warmups.index(item["xi0"])]
        for episode in item["episodes"]:
            policy = episode["kind"] == "policy"
            axis.scatter(
                episode["physical"],
                episode["semantic"],
                marker="*" if policy else "o",
                s=120 if policy else 25,
                color="C3" if policy else "C0",
                zorder=3 if policy else 2,
            )
            axis.annotate(
                episode["name"].replace(" PPO", ""),
                (episode["physical"], episode["semantic"]),
                fontsize=7,
                xytext=(3, 3),
                textcoords="offset points",
            )
        axis.set_title(f"{item['spec']}, xi0 = {item['xi0']:g}: tau {item['tau']:.2f}", fontsize=9)
        axis.set_xlabel("physical return (-sum |C_P|)")
        axis.set_ylabel("semantic return")
        axis.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def plot_steps(client, spec_id: str, item: dict, trained_on: dict, out: Path) -> None:
    """Per step, a semantic policy's reward and C_P against its own reward's best open-loop case."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cases = [e for e in item["episodes"] if e["kind"] == "open loop"]
    best = max(cases, key=lambda e: e["semantic"])
    for policy in (e for e in item["episodes"] if trained_on.get(e.get("run")) == item["spec"]):
        figure, (reward_axis, cp_axis) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        for episode, color in ((policy, "black"), (best, "C0")):
            rewards = cp_series_rewards(client, spec_id, episode["C_P"])
            steps = np.arange(1, len(rewards) + 1)
            label = f"{episode['name']}: semantic {rewards.sum():.2f}, physical {episode['physical']:.2f}"
            reward_axis.step(steps, rewards, where="mid", color=color, label=label)
            cp_axis.plot(steps, episode["C_P"], color=color)
        reward_axis.set_ylabel(f"semantic reward ({item['spec']})")
        reward_axis.set_title(f"from the warm-up xi0 = {item['xi0']:g}", fontsize=9)
        reward_axis.legend(fontsize=8)
        cp_axis.set_ylabel("C_P")
        cp_axis.set_yscale("symlog", linthresh=0.05)
        cp_axis.set_xlabel("control step (0.1 D/U)")
        for axis in (reward_axis, cp_axis):
            axis.grid(alpha=0.3)
        figure.tight_layout()
        figure.savefig(out / f"{policy['run']}__xi0-{item['xi0']:g}.png", dpi=110)
        plt.close(figure)


if __name__ == "__main__":
    sys.exit(main())
