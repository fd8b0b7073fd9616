"""The numbers a step's info carries, proposed without being named: an env often reports the very terms its reward
charges (controlgym's energy and effort, MuJoCo's distance and velocity penalties), which words over the named
quantities, or over raw observation components, may read less well.

The scalar info numbers that vary over the judged states, that no named quantity reads already, become
quantities of their own (levels, no target: the proxy tells which end is better), at most four, those whose ranks
follow the proxy's most closely first. The service proposes candidates over them in a second request, and both
answers are ranked together by the service's own key (`ok` first, then fewer failed checks, then tau-a).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence

import numpy as np
from linguafluid.proto.rest import ProposalRecord, ProposalResponse
from linguafluid.spec.correlation import rank_correlations
from linguafluid.spec.proposals import MAX_QUANTITIES
from linguafluid.spec.quantities import Quantity
from linguafluid.spec.scorer import NOT_STATE

NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]{0,63}$")  # a quantity's name: the info key as it stands
PREFIX = "info numbers: "  # what the merged ranking calls these candidates


def unnamed_info_quantities(
    infos: Sequence[Mapping[str, object]], physical: np.ndarray, named: Sequence[Quantity]
) -> list[Quantity]:
    """The info's scalar numbers that vary over the samples and that no named quantity reads, as quantities: at
    most MAX_QUANTITIES, by |Spearman rho| against the proxy (largest first), those with no ranking left out."""
    read = " ".join(q.expression for q in named)
    keys = sorted({key for info in infos for key in info})
    found: list[tuple[float, Quantity]] = []
    for key in keys:
        if key in NOT_STATE or not NAME.match(key) or f'info["{key}"]' in read or f"info['{key}']" in read:
            continue
        values = [info.get(key) for info in infos]
        if not all(isinstance(v, float | int) and not isinstance(v, bool) and math.isfinite(v) for v in values):
            continue  # absent somewhere, a vector, or not finite: not a number every state has
        column = np.asarray(values, dtype=np.float64)
        if np.ptp(column) == 0:
            continue
        _, rho = rank_correlations(column, np.asarray(physical, dtype=np.float64))
        if not math.isnan(rho) and rho != 0:
            found.append((abs(rho), Quantity(key, f'info["{key}"]')))
    found.sort(key=lambda pair: -pair[0])
    return [quantity for _, quantity in found[:MAX_QUANTITIES]]


def merged(named: ProposalResponse, unnamed: ProposalResponse) -> list[ProposalRecord]:
    """Both answers' proposals in one ranking, by the key the service ranks each with; the unnamed numbers'
    candidates named with PREFIX, ranks renumbered from 1."""
    records = [*named.proposals, *(p.model_copy(update={"name": PREFIX + p.name}) for p in unnamed.proposals)]
    records.sort(key=_key)
    return [record.model_copy(update={"rank": place}) for place, record in enumerate(records, start=1)]


def _key(record: ProposalRecord) -> tuple[bool, int, float]:
    tau = record.kendall_tau_a if record.kendall_tau_a is not None else -math.inf
    return record.verdict != "ok", len(record.reasons), -tau
