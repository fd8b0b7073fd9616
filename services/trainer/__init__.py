"""Trainer: SB3 PPO on semantic (or physical) rewards, evaluation against the physical metric, run folders."""
