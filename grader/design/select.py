"""Which candidates to propose: a greedy cover of the mistakes at the largest weakest margin (pure).

Each candidate scene has, per corpus mistake, the failing fraction the scene's gate gives it and
whether the scene's rule catches it (the gate, the SSIM floor or NaN pixels, as ``grader calibrate``
counts it). Calibrate's margin of a set of scenes is the weakest mistake's failing fraction at its
strongest scene; the best any set drawn from the candidates can reach is therefore

    tau = min over mistakes m of (max over eligible candidates c that catch m of failing(m, c)),

which every mistake can be caught at. The scenes are then a greedy set cover at that level: repeatedly
the candidate that catches the most mistakes not yet covered with a failing fraction of at least tau
(ties: the largest weakest fraction among them, then the largest sum of their logarithms), until every
catchable mistake is covered. Greedy set cover uses at most H(n) ≈ ln n + 1 times the fewest scenes
possible (Chvátal 1979); with tens of mistakes that is a handful of scenes.

References
----------
V. Chvátal, "A greedy heuristic for the set-covering problem", Mathematics of Operations Research 4(3), 1979.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Selection:
    chosen: tuple  # candidate keys, in the order picked
    level: float | None  # tau: the weakest margin the chosen set reaches (None: nothing catchable)
    uncatchable: tuple  # mistakes no eligible candidate catches
    strongest: dict  # mistake -> (candidate, failing fraction) of its strongest chosen scene


def select(results: dict, eligible, mistakes) -> Selection:
    """``results[candidate][mistake]`` → (failing fraction, caught); ``eligible``: the candidates every correct
    variant passes with margin (and whose reference is usable)."""
    eligible = [k for k in eligible if k in results]
    best = {}
    for m in mistakes:
        values = [results[k][m][0] for k in eligible if m in results[k] and results[k][m][1]]
        best[m] = max(values) if values else None
    uncatchable = tuple(m for m in mistakes if best[m] is None)
    catchable = [m for m in mistakes if best[m] is not None]
    if not catchable:
        return Selection((), None, uncatchable, {})
    level = min(v for v in best.values() if v is not None)  # the catchable mistakes' best

    def covers(k, open_):
        return [m for m in open_ if m in results[k] and results[k][m][1] and results[k][m][0] >= level]

    open_, chosen = set(catchable), []
    while open_:
        def rank(k):
            got = covers(k, open_)
            return (len(got), min((results[k][m][0] for m in got), default=0.0),
                    sum(math.log(max(results[k][m][0], 1e-6)) for m in got), -eligible.index(k))
        k = max((k for k in eligible if k not in chosen), key=rank)
        got = covers(k, open_)
        if not got:  # cannot happen: each open mistake has a candidate at >= level
            break
        chosen.append(k)
        open_ -= set(got)
    strongest = {}
    for m in catchable:
        pairs = [(results[k][m][0], k) for k in chosen if m in results[k] and results[k][m][1]]
        if pairs:
            ff, k = max(pairs)
            strongest[m] = (k, ff)
    return Selection(tuple(chosen), level, uncatchable, strongest)
