"""How well a semantic reward ranks states as the physical reward does: Kendall tau and Spearman rho."""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from scipy.stats import kendalltau, spearmanr


def rank_correlations(semantic: np.ndarray, physical: np.ndarray) -> tuple[float, float]:
    """(tau, rho); NaN where either series is constant (no ranking to agree with)."""
    if np.ptp(semantic) == 0 or np.ptp(physical) == 0:
        return math.nan, math.nan
    return float(kendalltau(semantic, physical).statistic), float(spearmanr(semantic, physical).statistic)


def mean_defined(values: Iterable[float | None]) -> float | None:
    """Mean of the values that are neither None nor NaN (rollouts without a ranking); None when there are none."""
    defined = [v for v in values if v is not None and not math.isnan(v)]
    return float(np.mean(defined)) if defined else None


def kendall_tau_a(semantic: np.ndarray, physical: np.ndarray) -> float:
    """Kendall's tau-a: concordant minus discordant pairs over all pairs, so that a tie in either series counts
    against the ranking (tau-b forgives ties: a reward of three levels that orders them rightly scores high, though
    it cannot tell apart most of the states). NaN where either series is constant."""
    tau_b, _ = rank_correlations(semantic, physical)
    if math.isnan(tau_b):
        return math.nan
    pairs = len(semantic) * (len(semantic) - 1) / 2
    untied = [pairs - sum(c * (c - 1) / 2 for c in np.unique(x, return_counts=True)[1]) for x in (semantic, physical)]
    return float(tau_b * math.sqrt(untied[0] * untied[1]) / pairs)
