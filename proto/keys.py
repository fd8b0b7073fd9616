"""Zenoh key expressions of LinguaFluid: the one place that spells them.

lf/sim/<task>/<worker>              liveliness token: the worker is up (trainers discover workers by it)
lf/sim/<task>/<worker>/spec         queryable: EnvSpec
lf/sim/<task>/<worker>/reset        queryable: ResetRequest -> ResetReply
lf/sim/<task>/<worker>/step         queryable: StepRequest -> StepReply
lf/sim/<task>/<worker>/state        publication: StateUpdate after every step
lf/sim/<task>/<worker>/frame        publication: Frame, a picture of the first env, only while subscribed
lf/train/<run>/progress             publication: TrainerProgress after every rollout
lf/train/lease/<holder>             liveliness token: a trainer holding leases on workers (linguafluid_pb2's
                                    ResetRequest.lease): while it is up, they serve that trainer only
"""

from __future__ import annotations

import re

ROOT = "lf/sim"
TRAIN_ROOT = "lf/train"
OPERATIONS = ("spec", "reset", "step")  # what a worker's queryable answers; everything else is unknown_operation
SPEC, RESET, STEP = OPERATIONS
_NAME = re.compile(r"^[A-Za-z0-9_.-]+$")


def check_name(kind: str, value: str) -> str:
    """Task and worker names are single key chunks: no '/', '*', '$', '?', '#' or spaces."""
    if not _NAME.match(value):
        raise ValueError(f"{kind} {value!r} must match {_NAME.pattern}")
    return value


def worker_key(task: str, worker: str) -> str:
    return f"{ROOT}/{check_name('task', task)}/{check_name('worker', worker)}"


def operation_key(task: str, worker: str, operation: str) -> str:
    return f"{worker_key(task, worker)}/{operation}"


def operations_pattern(task: str, worker: str) -> str:
    """What a worker's single queryable answers: every operation, known or not (unknown ones get an error)."""
    return f"{worker_key(task, worker)}/*"


def state_key(task: str, worker: str) -> str:
    return f"{worker_key(task, worker)}/state"


def frame_key(task: str, worker: str) -> str:
    return f"{worker_key(task, worker)}/frame"


def workers_pattern(task: str | None = None) -> str:
    """Liveliness tokens of every worker of a task (or of every task)."""
    return f"{ROOT}/{check_name('task', task) if task else '*'}/*"


def states_pattern(task: str | None = None) -> str:
    return f"{workers_pattern(task)}/state"


def frames_pattern(task: str | None = None) -> str:
    return f"{workers_pattern(task)}/frame"


def progress_key(run: str) -> str:
    return f"{TRAIN_ROOT}/{check_name('run', run)}/progress"


def progress_pattern() -> str:
    return f"{TRAIN_ROOT}/*/progress"


def lease_key(holder: str) -> str:
    return f"{TRAIN_ROOT}/lease/{check_name('lease holder', holder)}"


def leases_pattern() -> str:
    return f"{TRAIN_ROOT}/lease/*"


def parse_worker_key(key: str) -> tuple[str, str]:
    """(task, worker) from a liveliness or state key; a ValueError for any other key, one whose task or worker is
    not a name (`check_name`: a wildcard token `lf/sim/pendulum/*` names no worker) included."""
    parts = key.split("/")
    if len(parts) < 4 or "/".join(parts[:2]) != ROOT:
        raise ValueError(f"not a LinguaFluid worker key: {key!r}")
    return check_name("task", parts[2]), check_name("worker", parts[3])
