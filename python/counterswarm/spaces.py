"""Observation and action spaces.

When :mod:`gymnasium` is importable, :func:`box` and :func:`dict_space` return
``gymnasium.spaces.Box`` / ``gymnasium.spaces.Dict`` objects. Otherwise they return the
built-in :class:`Box` and :class:`Dict` below, which have the same attributes and methods
as Gymnasium's (``shape``, ``dtype``, ``low``, ``high``, ``sample()``, ``contains()``,
``seed()``, ``np_random``, ``in``), so code written against Gymnasium's spaces runs on them.
"""
from __future__ import annotations

from collections import OrderedDict
from typing import Any, Mapping, Optional, Sequence

import numpy as np

try:  # pragma: no cover - depends on the machine
    import gymnasium as _gym  # type: ignore

    HAVE_GYMNASIUM = True
except ImportError:  # pragma: no cover
    _gym = None
    HAVE_GYMNASIUM = False

__all__ = ["Space", "Box", "Dict", "Discrete", "box", "dict_space", "HAVE_GYMNASIUM"]


class Space:
    """Base class: a set of values with a seeded sampler (``gymnasium.spaces.Space``)."""

    def __init__(self, shape: Optional[Sequence[int]], dtype: Any, seed: Optional[int] = None):
        self._shape = None if shape is None else tuple(int(n) for n in shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random: Optional[np.random.Generator] = None
        if seed is not None:
            self.seed(seed)

    @property
    def shape(self):
        """The shape of a value (None for composite spaces)."""
        return self._shape

    @property
    def np_random(self) -> np.random.Generator:
        """The space's random generator (created unseeded on first use)."""
        if self._np_random is None:
            self.seed()
        return self._np_random  # type: ignore[return-value]

    def seed(self, seed: Optional[int] = None) -> list:
        """Seeds the sampler; returns ``[seed]``."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self, mask: Any = None) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    def contains(self, x: Any) -> bool:  # pragma: no cover - abstract
        raise NotImplementedError

    def __contains__(self, x: Any) -> bool:
        return self.contains(x)


class Box(Space):
    """A (possibly unbounded) box in R^n, ``gymnasium.spaces.Box``'s contract.

    ``low``/``high`` broadcast to ``shape``; ``±inf`` marks an unbounded component.
    ``sample()`` draws uniform in bounded components, normal in unbounded ones and
    exponential in half-bounded ones, as Gymnasium does.
    """

    def __init__(self, low: Any, high: Any, shape: Optional[Sequence[int]] = None,
                 dtype: Any = np.float32, seed: Optional[int] = None):
        dtype = np.dtype(dtype)
        if shape is None:
            shape = np.broadcast(np.asarray(low), np.asarray(high)).shape
        shape = tuple(int(n) for n in shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=dtype), shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box: low must be <= high in every component")
        super().__init__(shape, dtype, seed)

    def is_bounded(self, manner: str = "both") -> bool:
        below = bool(np.all(np.isfinite(self.low)))
        above = bool(np.all(np.isfinite(self.high)))
        if manner == "both":
            return below and above
        if manner == "below":
            return below
        if manner == "above":
            return above
        raise ValueError("manner must be 'both', 'below' or 'above'")

    def sample(self, mask: Any = None) -> np.ndarray:
        rng = self.np_random
        lo = self.low.astype(np.float64)
        hi = self.high.astype(np.float64)
        out = np.empty(self.shape, dtype=np.float64)
        fin_lo, fin_hi = np.isfinite(lo), np.isfinite(hi)
        both = fin_lo & fin_hi
        none = ~fin_lo & ~fin_hi
        lo_only = fin_lo & ~fin_hi
        hi_only = ~fin_lo & fin_hi
        out[both] = rng.uniform(lo[both], hi[both])
        out[none] = rng.normal(size=int(none.sum()))
        out[lo_only] = lo[lo_only] + rng.exponential(size=int(lo_only.sum()))
        out[hi_only] = hi[hi_only] - rng.exponential(size=int(hi_only.sum()))
        return np.clip(out, lo, hi).astype(self.dtype)

    def contains(self, x: Any) -> bool:
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                    and np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self) -> str:
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other: Any) -> bool:
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))


class Discrete(Space):
    """{start, ..., start + n - 1} (``gymnasium.spaces.Discrete``)."""

    def __init__(self, n: int, seed: Optional[int] = None, start: int = 0):
        if n < 1:
            raise ValueError(f"Discrete: n must be >= 1, got {n}")
        self.n = int(n)
        self.start = int(start)
        super().__init__((), np.int64, seed)

    def sample(self, mask: Any = None) -> np.int64:
        return np.int64(self.start + self.np_random.integers(self.n))

    def contains(self, x: Any) -> bool:
        if isinstance(x, (int, np.integer)) or (isinstance(x, np.ndarray) and x.shape == ()
                                                 and np.issubdtype(x.dtype, np.integer)):
            return self.start <= int(x) < self.start + self.n
        return False

    def __repr__(self) -> str:
        return f"Discrete({self.n})"


class Dict(Space):
    """An ordered dict of named sub-spaces (``gymnasium.spaces.Dict``)."""

    def __init__(self, spaces: Mapping[str, Space], seed: Optional[int] = None):
        self.spaces = OrderedDict(spaces)
        super().__init__(None, None, None)
        if seed is not None:
            self.seed(seed)

    def seed(self, seed: Optional[int] = None) -> list:
        super().seed(seed)
        seeds = [seed]
        # Sub-spaces get seeds drawn from this one, so one seed fixes every sample.
        ss = np.random.SeedSequence(seed)
        for space, child in zip(self.spaces.values(), ss.spawn(len(self.spaces))):
            space.seed(int(child.generate_state(1)[0]))
        return seeds

    def sample(self, mask: Any = None) -> "OrderedDict[str, Any]":
        return OrderedDict((k, s.sample()) for k, s in self.spaces.items())

    def contains(self, x: Any) -> bool:
        if not isinstance(x, Mapping) or set(x.keys()) != set(self.spaces.keys()):
            return False
        return all(s.contains(x[k]) for k, s in self.spaces.items())

    def __getitem__(self, key: str) -> Space:
        return self.spaces[key]

    def keys(self):
        return self.spaces.keys()

    def items(self):
        return self.spaces.items()

    def __iter__(self):
        return iter(self.spaces)

    def __len__(self) -> int:
        return len(self.spaces)

    def __repr__(self) -> str:
        return "Dict(" + ", ".join(f"{k!r}: {s}" for k, s in self.spaces.items()) + ")"


def box(low: Any, high: Any, shape: Sequence[int], dtype: Any = np.float32):
    """A Box: ``gymnasium.spaces.Box`` when gymnasium is importable, else :class:`Box`."""
    if HAVE_GYMNASIUM:  # pragma: no cover
        return _gym.spaces.Box(low=np.broadcast_to(np.asarray(low, dtype), shape),
                               high=np.broadcast_to(np.asarray(high, dtype), shape),
                               shape=tuple(shape), dtype=dtype)
    return Box(low, high, shape, dtype)


def dict_space(spaces: Mapping[str, Any]):
    """A Dict: ``gymnasium.spaces.Dict`` when gymnasium is importable, else :class:`Dict`."""
    if HAVE_GYMNASIUM:  # pragma: no cover
        return _gym.spaces.Dict(OrderedDict(spaces))
    return Dict(spaces)
