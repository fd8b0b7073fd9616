"""LinguaFluid: reinforcement learning on semantic rewards, as a reward-as-a-service system.

Importing `linguafluid` registers the Gymnasium ids (`LinguaFluid/Burgers-v0`, ...) where Gymnasium is installed,
so `gymnasium.make("LinguaFluid/Burgers-v0")` works after any LinguaFluid import (Gymnasium 1.x has no plugin
hook). Registration records entry points only; no env module is imported until an env is made.
"""

__version__ = "0.1.0"


def _register_gymnasium_ids() -> None:
    try:
        import gymnasium  # noqa: F401
    except ImportError:  # the embedder's image has no Gymnasium
        return
    from linguafluid.sim.tasks import register_envs

    register_envs()


_register_gymnasium_ids()
