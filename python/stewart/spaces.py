"""A box of real vectors, to Gymnasium's documented `spaces.Box` interface (low, high, shape,
dtype, sample, contains, seed), for where Gymnasium is not installed: stewart.gym uses
Gymnasium's own Box where it is there, and this one otherwise, so that an environment's
spaces mean the same either way."""
from typing import Any, Optional, Sequence, Union

import numpy as np


class Box:
    def __init__(self, low: Union[float, np.ndarray], high: Union[float, np.ndarray],
                 shape: Optional[Sequence[int]] = None, dtype: Any = np.float32, seed: Optional[int] = None) -> None:
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low) if np.ndim(low) else np.shape(high)
        self.shape = tuple(int(n) for n in shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        if np.any(np.isnan(self.low)) or np.any(np.isnan(self.high)) or np.any(self.low > self.high):
            raise ValueError("Box wants low <= high, neither NaN")
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed: Optional[int] = None) -> list:
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self) -> np.ndarray:
        """Uniform where bounded on both sides, normal where unbounded, as Gymnasium's Box."""
        lo, hi = self.low.astype(np.float64), self.high.astype(np.float64)
        out = self.np_random.normal(size=self.shape)
        both = np.isfinite(lo) & np.isfinite(hi)
        out[both] = self.np_random.uniform(lo[both], hi[both])
        below = np.isfinite(lo) & ~np.isfinite(hi)
        out[below] = lo[below] + self.np_random.exponential(size=int(below.sum()))
        above = ~np.isfinite(lo) & np.isfinite(hi)
        out[above] = hi[above] - self.np_random.exponential(size=int(above.sum()))
        return out.astype(self.dtype)

    def contains(self, x: Any) -> bool:
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape and np.all(x >= self.low)
                    and np.all(x <= self.high))

    def __contains__(self, x: Any) -> bool:
        return self.contains(x)

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

    def __repr__(self) -> str:
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"
