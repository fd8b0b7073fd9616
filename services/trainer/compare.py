"""`compare RUN...`: the paper's table from evaluated runs.

One row per task, env version and arguments, PPO variant and semantic reward (the paper's template and our default
are separate rows of one task; CylinderWake-v1 and -v2 runs are separate rows, each compared with physical PPO on its
own env, and so are runs that explored with gSDE or normalized with VecNormalize, compared with physical PPO that
did, and runs whose env took other make arguments, such as the cylinder trained from two warm-ups): Kendall tau
and Spearman rho between the semantic and the physical reward on the semantic runs' rollouts, the physical return
of semantic-reward PPO (the paper's "R. Reward") and of physical-reward PPO ("T. PPO Reward"). Each return is
the mean over seeds of each seed's mean evaluation return, +- the standard deviation across seeds; the per-seed
means follow, so a reader can check a per-seed target.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import yaml
from linguafluid.spec.correlation import mean_defined
from linguafluid.trainer.records import RUN_RECORD, EvalRecord, RunRecord
from linguafluid.trainer.tables import format_correlation

UNLABELLED = "custom"  # a semantic run whose record names no label (a folder from before labels were kept)


def load_evals(run_dirs: list[Path]) -> list[dict[str, Any]]:
    """Each run's eval.json, with `reward_label` added: which semantic reward the run trained on."""
    evals = []
    for run_dir in run_dirs:
        path = run_dir / "eval.json"
        if not path.exists():
            raise FileNotFoundError(
                f"{run_dir} has no eval.json: run `python -m linguafluid.trainer evaluate {run_dir}`"
            )
        record = EvalRecord.read(path).model_dump()
        run = RunRecord.read(run_dir) if (run_dir / RUN_RECORD).exists() else None
        # fixed when it trained (runs/<run>/run.json), never read off the configs as they are now
        record["reward_label"] = (run.reward_label if run is not None else None) or UNLABELLED
        record["env_id"], record["training"], record["env_kwargs"] = run_kind(run_dir / "config.yaml")
        evals.append(record)
    return evals


def env_id(config_path: Path) -> str:
    """The env a run trained on (its saved config's `env.id`), or "" where the folder has no config."""
    if not config_path.exists():
        return ""
    return str(((yaml.safe_load(config_path.read_text()) or {}).get("env") or {}).get("id", ""))


def env_kwargs(config_path: Path) -> str:
    """The make arguments a run's env trained with (its saved config's `env.kwargs`) as "xi0=[0, 12]", or "" where
    it took none."""
    if not config_path.exists():
        return ""
    kwargs = ((yaml.safe_load(config_path.read_text()) or {}).get("env") or {}).get("kwargs") or {}
    return ", ".join(f"{key}={value}" for key, value in sorted(kwargs.items()))


def training(config_path: Path) -> str:
    """How a run's PPO departs from the plain one: "gSDE exploration" (state-dependent noise, `ppo.use_sde`; else
    SB3's per-step noise) and "VecNormalize" (`ppo.normalize`: RL-Zoo's normalization), or "" for neither."""
    if not config_path.exists():
        return ""
    ppo = (yaml.safe_load(config_path.read_text()) or {}).get("ppo") or {}
    return ", ".join(
        name for name, on in (("gSDE exploration", ppo.get("use_sde")), ("VecNormalize", ppo.get("normalize"))) if on
    )


def paper_table(evals: list[dict[str, Any]]) -> str:
    header = (
        "| task | semantic reward | tau | rho | semantic-PPO return | physical-PPO return | zero / random action "
        "| seeds (sem / phys) |\n"
        "|---|---|---|---|---|---|---|---|"
    )
    rows = []
    for task in sorted({e["task"] for e in evals}):
        envs = sorted({e.get("env_id", "") for e in evals if e["task"] == task})
        for env in envs:  # a task trained on two env versions: a row group each, named by the version
            of_env = [e for e in evals if e["task"] == task and e.get("env_id", "") == env]
            # runs that explored differently, or whose env took other make arguments, are compared only with
            # their own kind, physical PPO included
            for kind in sorted({_variant(e) for e in of_env}):
                trained, kwargs = kind
                parts = [env.rsplit("/", 1)[-1] or "unknown env"] if len(envs) > 1 else []
                parts += [trained] if trained else []
                parts += [f"env {kwargs}"] if kwargs else []
                name = f"{task} ({', '.join(parts)})" if parts else task
                rows += _task_rows(name, [e for e in of_env if _variant(e) == kind])
    return "\n".join([header, *rows])


def _variant(record: dict[str, Any]) -> tuple[str, str]:
    """How a run's training departs from the plain one: its PPO (`training`) and its env's make arguments."""
    return record.get("training", ""), record.get("env_kwargs", "")


def _task_rows(name: str, evals: list[dict[str, Any]]) -> list[str]:
    physical = [e for e in evals if e["reward"] == "physical"]
    semantic = [e for e in evals if e["reward"] == "semantic"]
    labels = sorted({e["reward_label"] for e in semantic}, key=lambda label: (label != "default", label)) or ["-"]
    rows = []
    for label in labels:
        runs = [e for e in semantic if e["reward_label"] == label]
        correlations = runs or physical
        tau = format_correlation(mean_defined(e["kendall_tau_mean"] for e in correlations))
        rho = format_correlation(mean_defined(e["spearman_rho_mean"] for e in correlations))
        rows.append(
            f"| {name} | {label} | {tau} | {rho} | {_returns(runs)} | {_returns(physical)} | {_baselines(evals)} | "
            f"{len(runs)} / {len(physical)} |"
        )
    return rows


def _baselines(evals: list[dict[str, Any]]) -> str:
    """The zero- and random-action returns (`evaluate`'s baselines), means over the group's evaluations that have
    them: one env and its arguments, so any run's are the group's."""
    taken = [e["baselines"] for e in evals if e.get("baselines")]
    if not taken:
        return "-"
    zero = [b["zero"] for b in taken if "zero" in b]
    random = np.mean([b["random"] for b in taken])
    return f"{np.mean(zero):.1f} / {random:.1f}" if zero else f"- / {random:.1f}"


def _returns(evals: list[dict[str, Any]]) -> str:
    if not evals:
        return "-"
    means = np.array([e["physical_return_mean"] for e in sorted(evals, key=lambda e: e["seed"])])
    if len(means) == 1:
        return f"{means[0]:.1f} ± {evals[0]['physical_return_std']:.1f} (1 seed, std over episodes)"
    per_seed = ", ".join(f"{m:.1f}" for m in means)
    return f"{means.mean():.1f} ± {means.std():.1f} ({per_seed})"


def run_kind(config_path: Path) -> tuple[str, str, str]:
    """(env id, training, env arguments) of a run's saved config: runs of one kind share the table's rows."""
    return env_id(config_path), training(config_path), env_kwargs(config_path)


def committed_baseline(task: str, results: Path, kind: tuple[str, str, str] | None = None) -> str | None:
    """A line on the physical-reward PPO runs of `task` (of `run_kind` `kind`, where given) among the run folders in
    `results` (what a new run is compared with: `run --baseline`), or None where there are none."""
    folders = sorted(p.parent for p in results.glob(f"{task}__physical__*/eval.json"))
    evals = [e for e in load_evals(folders) if kind is None or (e["env_id"], *_variant(e)) == kind]
    if not evals:
        return None
    steps = sorted({e["timesteps"] for e in evals})
    return (
        f"physical-reward PPO on {task}, in {results} ({len(evals)} seed{'s' * (len(evals) != 1)}, "
        f"{', '.join(f'{s:,}' for s in steps)} steps): {_returns(evals)}"
    )
