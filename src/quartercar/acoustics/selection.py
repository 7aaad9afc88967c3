"""Choosing an RNC's reference set: the best ``n`` of the candidates by a score that is cheap to evaluate for many
sets at once (``docs/model.md``, "Choosing the references").

Up to :data:`EXHAUSTIVE_MAX` candidates every subset of each size is scored (70 sets of 4 of 8). Beyond, the sets
grow greedily: each size adds to the last the candidate that raises the score most, which for the non-causal bound
is the largest gain in multiple coherence given the references already chosen (the partial coherence of the
candidate, the others removed: Bendat & Piersol, *Random Data*, 2010, section 7.3; the sequential orthogonalisation
of BBN's 1995 RNC study). The greedy sets are nested; the exhaustive ones need not be.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np

__all__ = ["EXHAUSTIVE_MAX", "best_subsets"]

#: The most candidates searched exhaustively.
EXHAUSTIVE_MAX = 8


def best_subsets(score, count: int, largest: int, exhaustive_max: int = EXHAUSTIVE_MAX) -> tuple[list, str]:
    """``([best set of 1, best set of 2, ...], method)``: the highest-scoring subsets of ``range(count)`` of each
    size up to ``largest``, each a sorted tuple of indices; ``method`` is ``"exhaustive"`` or ``"greedy"``.

    ``score(subsets)`` takes an ``(C, n)`` integer array and returns the ``C`` scores (higher is better)."""
    largest = min(largest, count)
    best = []
    if count <= exhaustive_max:
        for n in range(1, largest + 1):
            subsets = np.array(list(combinations(range(count), n)))
            best.append(tuple(int(i) for i in subsets[int(np.argmax(score(subsets)))]))
        return best, "exhaustive"
    chosen: tuple = ()
    for _ in range(largest):
        rest = [i for i in range(count) if i not in chosen]
        subsets = np.array([sorted((*chosen, i)) for i in rest])
        chosen = tuple(int(i) for i in subsets[int(np.argmax(score(subsets)))])
        best.append(chosen)
    return best, "greedy"
