"""Simulation: pure physics cores, Gymnasium envs around them, and workers that serve envs over Zenoh."""
