"""`linguafluid.trainer.remote.RemoteVecEnv`, the import path the docs give users: the class lives in
`linguafluid.trainer.vecenvs.remote` with the trainer's other vector envs."""

from linguafluid.trainer.vecenvs.remote import RemoteVecEnv, WorkerError

__all__ = ["RemoteVecEnv", "WorkerError"]
