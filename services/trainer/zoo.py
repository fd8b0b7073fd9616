"""PPO settings for Gymnasium ids that are not ours: RL-Baselines3-Zoo's tuned `hyperparams/ppo.yml`, read from
the `rl_zoo3` package's own file (installed without its dependencies: none of its code is imported), else the
paper's (`PPOConfig`'s defaults) with its budget.

An id RL-Zoo does not list under its own version takes the entry of the newest version it lists
(InvertedDoublePendulum-v5 takes -v2's). Everything of an entry becomes a config field: `normalize` (VecNormalize),
`lin_X` schedules, and `policy_kwargs` (log_std_init, ortho_init, activation_fn, net_arch). What a config cannot
carry (frame stacking, env wrappers, a policy other than MlpPolicy) is refused by name.
"""

from __future__ import annotations

import ast
import importlib.util
import logging
import re
from functools import cache
from pathlib import Path
from typing import Any

import yaml

log = logging.getLogger("linguafluid.trainer")

# RL-Zoo's keys that are PPO's own arguments, taken as they are
_PPO_KEYS = {
    "batch_size",
    "clip_range",
    "ent_coef",
    "gae_lambda",
    "gamma",
    "learning_rate",
    "max_grad_norm",
    "n_epochs",
    "n_steps",
    "sde_sample_freq",
    "use_sde",
    "vf_coef",
}
_POLICY_KWARGS = {"log_std_init", "ortho_init", "activation_fn", "net_arch"}
_ACTIVATIONS = {"nn.Tanh": "tanh", "nn.ReLU": "relu"}


class ZooError(ValueError):
    pass


def zoo_file() -> Path | None:
    """rl_zoo3's hyperparams/ppo.yml, where the package is installed (found without importing it)."""
    found = importlib.util.find_spec("rl_zoo3")
    if found is None or not found.submodule_search_locations:
        return None
    path = Path(next(iter(found.submodule_search_locations))) / "hyperparams" / "ppo.yml"
    return path if path.exists() else None


@cache
def _table() -> dict[str, dict[str, Any]]:
    path = zoo_file()
    return yaml.safe_load(path.read_text()) if path is not None else {}


def zoo_entry(env_id: str) -> tuple[str, dict[str, Any]] | None:
    """(the id RL-Zoo tunes, its entry) for `env_id`: its own, else the newest version of the same name."""
    table = _table()
    if env_id in table:
        return env_id, table[env_id]
    name = re.sub(r"-v\d+$", "", env_id)
    versions = [(int(m.group(1)), key) for key in table if (m := re.fullmatch(re.escape(name) + r"-v(\d+)", key))]
    if not versions:
        return None
    key = max(versions)[1]
    return key, table[key]


def zoo_ppo(env_id: str) -> tuple[dict[str, Any], int, int]:
    """(the PPO section of a config, n_envs, timesteps) for `env_id`: RL-Zoo's where listed, else the paper's."""
    from linguafluid.trainer.config import PPOConfig, TaskConfig

    found = zoo_entry(env_id)
    if found is None:
        return PPOConfig().model_dump(), 1, TaskConfig.model_fields["timesteps"].default
    key, entry = found
    try:
        settings = ppo_settings(key, entry)
    except ZooError as error:
        log.warning("%s; the paper's PPO settings instead", error)
        return PPOConfig().model_dump(), 1, TaskConfig.model_fields["timesteps"].default
    return PPOConfig(**settings).model_dump(), int(entry.get("n_envs", 1)), int(float(entry["n_timesteps"]))


def ppo_settings(key: str, entry: dict[str, Any]) -> dict[str, Any]:
    """One RL-Zoo entry as PPOConfig's fields; a ZooError names what a config cannot carry."""
    unsupported = set(entry) - _PPO_KEYS - {"n_envs", "n_timesteps", "normalize", "policy", "policy_kwargs"}
    if unsupported or entry.get("policy", "MlpPolicy") != "MlpPolicy":
        raise ZooError(f"RL-Zoo's {key} uses {', '.join(sorted(unsupported)) or entry['policy']}, which configs lack")
    settings = {name: entry[name] for name in _PPO_KEYS & set(entry)}
    normalize = entry.get("normalize", False)
    if isinstance(normalize, str):  # "{'norm_obs': False, 'norm_reward': True}": either part turns it on
        normalize = any(ast.literal_eval(normalize).values())
    settings["normalize"] = bool(normalize)
    if "policy_kwargs" in entry:
        settings.update(policy_kwargs(key, entry["policy_kwargs"]))
    return settings


def policy_kwargs(key: str, text: str) -> dict[str, Any]:
    """RL-Zoo's `"dict(log_std_init=-2, ortho_init=False, activation_fn=nn.ReLU, net_arch=dict(pi=[256], vf=[256]))"`
    as config fields, read by syntax tree (never evaluated)."""
    try:
        call = ast.parse(text.strip(), mode="eval").body
    except SyntaxError as error:
        raise ZooError(f"RL-Zoo's {key}: policy_kwargs {text!r}: {error}") from None
    if not (isinstance(call, ast.Call) and isinstance(call.func, ast.Name) and call.func.id == "dict"):
        raise ZooError(f"RL-Zoo's {key}: policy_kwargs {text!r} is not dict(...)")
    fields: dict[str, Any] = {}
    for keyword in call.keywords:
        if keyword.arg not in _POLICY_KWARGS:
            raise ZooError(f"RL-Zoo's {key}: policy_kwargs {keyword.arg!r} is not carried by configs")
        fields[keyword.arg] = _value(key, keyword.value)
    return fields


def _value(key: str, node: ast.expr) -> Any:
    if isinstance(node, ast.Attribute):  # nn.ReLU
        name = ast.unparse(node)
        if name not in _ACTIVATIONS:
            raise ZooError(f"RL-Zoo's {key}: activation {name} is not one of {', '.join(_ACTIVATIONS)}")
        return _ACTIVATIONS[name]
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict":  # dict(pi=, vf=)
        return {keyword.arg: _value(key, keyword.value) for keyword in node.keywords}
    try:
        return ast.literal_eval(node)
    except ValueError:
        raise ZooError(f"RL-Zoo's {key}: cannot read {ast.unparse(node)!r}") from None
