"""Contracts between LinguaFluid services: REST schemas of the embedder, Zenoh messages and key expressions."""
