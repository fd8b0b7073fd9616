"""A proposed reward spec, and what it was built from and judged with (`linguafluid.spec.proposals`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from linguafluid.spec.judging import SampleJudgement
from linguafluid.spec.weighted import AnySpec

# words: a sentence of every quantity's words; numbers: every quantity's plain number; part: one quantity's words
# alone; weighted: parts summed with fitted weights; equal: parts summed with equal weights
KINDS = ("words", "numbers", "part", "weighted", "equal")


@dataclass
class Candidate:
    """One proposed spec, and what it was built from and judged with."""

    name: str
    spec: AnySpec
    descriptions: list[str]  # each sample's sentence
    unexplained_by_words: float  # share of the proxy's variance within states that share a sentence
    # a weighted candidate's: 1 - R^2 of the proxy's least-squares fit on its parts' rewards (None for the others)
    unexplained_by_parts: float | None = None
    judgement: SampleJudgement | None = None
    tau_a: float = math.nan  # the ranking's key (correlation.kendall_tau_a)
    rank: int = 0
    kind: str = "words"  # KINDS: what the candidate reads, for a choice that spans them (refinement's trials)

    @property
    def sentences(self) -> list[str]:
        """The distinct sentences to embed, in first-seen order."""
        return list(dict.fromkeys(self.descriptions))

    def summary(self) -> dict[str, Any]:
        judged = self.judgement
        return {
            "rank": self.rank,
            "name": self.name,
            "id": self.spec.id,
            "spec": self.spec.model_dump(exclude_none=True),
            "verdict": judged.verdict if judged else None,
            "reasons": judged.reasons if judged else [],
            "kendall_tau": _finite(judged.kendall_tau) if judged else None,
            "kendall_tau_a": _finite(self.tau_a),
            "spearman_rho": _finite(judged.spearman_rho) if judged else None,
            "spread": judged.spread if judged else None,
            "distinct_sentences": len(self.sentences),
            "unexplained_by_words": self.unexplained_by_words,
            "unexplained_by_parts": self.unexplained_by_parts,
            "kind": self.kind,
        }


def _finite(value: float) -> float | None:
    return None if math.isnan(value) else value
