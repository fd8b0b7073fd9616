"""LinguaFluid: reinforcement learning on semantic rewards, as a reward-as-a-service system."""

__version__ = "0.1.0"
