"""controlgym's PDE suite as Gymnasium envs: `controlgym/<Name>-v0`, registered on `import linguafluid` where the
`controlgym` package is installed (`make setup` installs it; see docs/simulation.md#controlgym).

controlgym 1.0 is not Gymnasium-clean, and `ControlgymPDEEnv` gives its envs Gymnasium's semantics while stepping
controlgym's own class, so the state is controlgym's to the bit (tests/sim/test_controlgym.py):
- `reset(seed=, options=)`: the seed reseeds the one generator controlgym draws from (Gymnasium's `np_random`,
  the same stream as controlgym's `reset(seed=)`); `options={"state": array}` starts from a given state;
- the observation is of the state *after* the step (controlgym returns the one before it), with the sensor noise
  drawn from a stream of its own, so controlgym's draws (initial state, process noise) are left as they are;
- the time limit (`n_steps`) is truncation; a reward outside `reward_limit` or a state that left float32 (a
  blow-up) is termination (controlgym reports the first as `truncated`, the second not at all); observations and
  rewards stay finite float32 numbers through a blow-up;
- the action space is a bounded float32 Box (`action_limit`, 1 by default: controlgym's is unbounded), actions
  clipped to it; observations are float32;
- `info` carries `energy`, the mean square of the state's distance to its target over the grid, and `effort`, the
  mean square of the action applied; controlgym's reward charges both, summed over points and actuators:
  reward = -(Q_weight * n_state * energy(before the step) + R_weight * n_action * effort).

Default sizes are smaller than controlgym's (fewer grid points, fewer integration steps per control step:
`DEFAULT_SIZES`) so that PPO learns on 2 cores; controlgym's own are one `env.kwargs` away. numpy's BLAS is held to
one thread in the process that makes one: its matrices are small, and two threads stepped it 4x slower."""

from __future__ import annotations

import math
import warnings
from types import ModuleType
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

# our id's name -> controlgym's id
PDE_ENVS: dict[str, str] = {
    "AllenCahn": "allen_cahn",
    "Burgers": "burgers",
    "CahnHilliard": "cahn_hilliard",
    "ConvectionDiffusionReaction": "convection_diffusion_reaction",
    "Fisher": "fisher",
    "GinzburgLandau": "ginzburg_landau",
    "KortewegDeVries": "korteweg_de_vries",
    "KuramotoSivashinsky": "kuramoto_sivashinsky",
    "Schrodinger": "schrodinger",
    "Wave": "wave",
}

# 64 grid points (controlgym: 128-256) and at most 10 integration steps per control step (controlgym: 10-1,000),
# chosen by studies/controlgym_sizes.py: the energy trajectory under zero and random actions against controlgym's
# own sizes over 60 steps (docs/simulation.md#controlgym).
DEFAULT_SIZES: dict[str, dict[str, Any]] = {
    "AllenCahn": {"n_state": 64, "integration_time": 0.01},
    "Burgers": {"n_state": 64, "integration_time": 0.01},
    "CahnHilliard": {"n_state": 64, "integration_time": 0.01},
    "ConvectionDiffusionReaction": {"n_state": 64},
    "Fisher": {"n_state": 64, "integration_time": 0.01},
    "GinzburgLandau": {"n_state": 64},
    "KortewegDeVries": {"n_state": 64, "integration_time": 0.001},
    "KuramotoSivashinsky": {"n_state": 64, "integration_time": 0.05},
    "Schrodinger": {"n_state": 64},
    "Wave": {"n_state": 64},
}

FLOAT32_MAX = float(np.finfo(np.float32).max)
DEFAULT_ACTION_LIMIT = 1.0  # controlgym's LQR acts within +-0.6 on its linear envs
ID_PREFIX = "controlgym/"


def env_ids() -> list[str]:
    return [f"{ID_PREFIX}{name}-v0" for name in PDE_ENVS]


def import_controlgym() -> ModuleType:
    """`import controlgym`, without the side effect of its controllers' module: `warnings.filterwarnings("error")`
    for the whole process, which turns every later warning anywhere (Gymnasium's, SB3's) into an exception."""
    with warnings.catch_warnings():  # the filters as they were, restored on leaving
        import controlgym
    return controlgym


def limit_blas_threads() -> None:
    """One BLAS thread in this process: controlgym's steps are many small matrix products and FFTs, which a second
    thread only slows (4x, measured on 2 cores)."""
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1, user_api="blas")


class ControlgymPDEEnv(gym.Env[np.ndarray, np.ndarray]):
    """One of controlgym's PDE envs (`pde`, controlgym's own object) with Gymnasium's semantics (module doc)."""

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012  (Gymnasium's own attribute)

    def __init__(self, pde_id: str, *, action_limit: float | None = DEFAULT_ACTION_LIMIT, **kwargs: Any) -> None:
        controlgym = import_controlgym()
        if pde_id not in PDE_ENVS.values():
            raise ValueError(f"controlgym has no PDE env {pde_id!r}; known: {', '.join(PDE_ENVS.values())}")
        if action_limit is not None and not action_limit > 0:
            raise ValueError(f"action_limit must be > 0 (or None: unbounded), got {action_limit}")
        limit_blas_threads()
        self.pde = controlgym.make(pde_id, action_limit=action_limit, **kwargs)
        pde = self.pde
        self.action_space = spaces.Box(-pde.action_limit, pde.action_limit, (pde.n_action,), np.float32)
        self.observation_space = spaces.Box(
            -pde.observation_limit, pde.observation_limit, (pde.n_observation,), np.float32
        )
        self._low, self._high = self.action_space.low.astype(np.float64), self.action_space.high.astype(np.float64)
        self._sensor_std = float(np.sqrt(pde.sensor_noise_cov))
        self._sensor_rng: np.random.Generator | None = None

    @property
    def state(self) -> np.ndarray:
        """The PDE's state on its grid (controlgym's `state`; not a copy)."""
        return self.pde.state

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None or self._sensor_rng is None:
            self.pde.rng = self.np_random  # controlgym draws from Gymnasium's generator: one stream, one seed
            seed_sequence = self.np_random.bit_generator.seed_seq
            assert isinstance(seed_sequence, np.random.SeedSequence)  # (Gymnasium seeds PCG64 with one)
            self._sensor_rng = np.random.Generator(np.random.PCG64(seed_sequence.spawn(1)[0]))
        state = (options or {}).get("state")
        self.pde.reset(state=None if state is None else np.asarray(state, dtype=np.float64))
        return self._observe(), self._info(np.zeros(self.pde.n_action))

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        applied = np.minimum(
            np.maximum(np.asarray(action, dtype=np.float64).reshape(self.pde.n_action), self._low), self._high
        )
        with np.errstate(over="ignore", invalid="ignore"):  # a blow-up is termination, below
            _, reward, _, out_of_range, _ = self.pde.step(applied)
            observation = self._observe()
        blown_up = not np.isfinite(observation).all()
        if blown_up:
            observation = np.nan_to_num(observation, nan=0.0)  # +-inf become float32's extremes
        reward = float(reward)
        terminated = bool(out_of_range) or blown_up or not math.isfinite(reward)
        truncated = not terminated and self.pde.step_count >= self.pde.n_steps
        # within float32's range, as the trainers' buffers hold it (beyond, it became -inf and NaN in VecNormalize);
        # in plain floats: numpy's nan_to_num and clip on one number cost 14 us, a tenth of a small env's step
        reward = min(max(-FLOAT32_MAX if math.isnan(reward) else reward, -FLOAT32_MAX), FLOAT32_MAX)
        return observation, reward, terminated, truncated, self._info(applied)

    def _observe(self) -> np.ndarray:
        """C @ state plus the sensor noise, from this env's own stream, as float32."""
        observation = self.pde.C @ self.pde.state
        if self._sensor_std:
            assert self._sensor_rng is not None
            observation = observation + self._sensor_std * self._sensor_rng.standard_normal(observation.shape)
        return observation.astype(np.float32)

    def _info(self, action: np.ndarray) -> dict[str, Any]:
        # mean squares as dot products: np.mean costs 5-8 us on vectors this short, a dot product 1
        with np.errstate(over="ignore", invalid="ignore"):
            distance = self.pde.state - self.pde.target_state
            energy = float(distance @ distance) / distance.size
        return {"energy": energy, "effort": float(action @ action) / action.size}
