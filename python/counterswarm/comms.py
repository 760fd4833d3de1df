"""Radio models and the line-formation benchmark as functions over NumPy arrays
(docs/comms.md, docs/formation.md). ``config`` is the ``[radio]`` table (or the formation
trial's table) as a dict or TOML text; unknown keys raise KeyError, bad values ValueError.
"""
from __future__ import annotations

from typing import Any, Optional, Tuple

import numpy as np

from . import _core

__all__ = ["delivery_probability", "links", "link_matrix", "formation_trial"]


def delivery_probability(config: Any, distances_m: Any) -> np.ndarray:
    """The radio's analytic probability of delivering one message over each distance (m)
    (range cap included; before k-nearest / bandwidth selection)."""
    return _core.radio_delivery_probability(config, np.asarray(distances_m, np.float64))


def links(config: Any, positions: Any, round_key: int = 0) -> Tuple[np.ndarray, np.ndarray]:
    """One round's links among N agents at ``positions`` (N, 2) metres, as CSR arrays
    ``(offsets (N+1,), senders)``: receiver j hears ``senders[offsets[j]:offsets[j+1]]``
    (ascending). The same ``round_key`` gives the same links (the C++ rule)."""
    return _core.radio_links(config, np.asarray(positions, np.float64), int(round_key))


def link_matrix(config: Any, positions: Any, round_key: int = 0) -> np.ndarray:
    """The same links as a dense (N, N) bool matrix ``M[receiver, sender]``."""
    offsets, senders = links(config, positions, round_key)
    n = len(offsets) - 1
    m = np.zeros((n, n), bool)
    recv = np.repeat(np.arange(n), np.diff(offsets))
    m[recv, senders] = True
    return m


def formation_trial(config: Any = None, seed: int = 0, positions: Optional[Any] = None) -> dict:
    """One line-formation trial (``counterswarm formation run``'s engine): converged,
    rounds, ols_residual, orth_residual, mean_in_degree, links and the final positions
    (N, 2). ``positions`` replaces the seeded spawn."""
    return _core.formation_trial(config, int(seed), None if positions is None else
                                 np.asarray(positions, np.float64))
