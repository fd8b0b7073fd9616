"""The part of SB3's VecEnv interface that reaches into single envs, for vector envs that have none to reach into
(RemoteVecEnv's envs live in workers, LocalVecEnv's in one batched solver): `render_mode` reads as None, nothing is
wrapped, and the rest is refused by name."""

from __future__ import annotations

from typing import Any

from stable_baselines3.common.vec_env.base_vec_env import VecEnv


class OpaqueVecEnv(VecEnv):
    def _seeds_for_reset(self) -> list[int] | None:
        """The seeds `seed()` set for the next reset: one per env, or None. Reset options have nowhere to go."""
        if any(self._options):
            raise NotImplementedError(f"{type(self).__name__} does not pass reset options to its envs")
        seeds = self._seeds
        if any(s is None for s in seeds) and not all(s is None for s in seeds):
            raise ValueError("seed every env or none")
        return None if seeds[0] is None else [int(s) for s in seeds if s is not None]

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        if attr_name == "render_mode":
            return [None for _ in self._indices(indices)]
        raise AttributeError(f"{type(self).__name__} does not expose its envs' attribute {attr_name!r}")

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        raise AttributeError(f"{type(self).__name__} cannot set attributes of its envs")

    def env_method(self, method_name: str, *args: Any, indices: Any = None, **kwargs: Any) -> list[Any]:
        raise AttributeError(f"{type(self).__name__} cannot call methods of its envs")

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False for _ in self._indices(indices)]

    def _indices(self, indices: Any) -> list[int]:
        num_envs = getattr(self, "num_envs", 0)  # 0 while a constructor has not got that far
        if indices is None:
            return list(range(num_envs))
        return [indices] if isinstance(indices, int) else list(indices)
