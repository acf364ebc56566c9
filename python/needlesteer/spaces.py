"""A Box with Gymnasium's interface, for when gymnasium is not installed (docs/python.md).

needlesteer.gym uses gymnasium.spaces.Box when gymnasium is importable, else this class: the
same shape, low, high, dtype, sample(), contains() and seed().
"""
import numpy as np


class Box:
    """A (possibly unbounded) box in R^n: low <= x <= high element-wise."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low) if np.ndim(low) else np.shape(high)
        self.shape = tuple(int(n) for n in shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box: low > high")
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    @property
    def np_random(self):
        return self._rng

    def is_bounded(self, manner="both"):
        below, above = np.all(np.isfinite(self.low)), np.all(np.isfinite(self.high))
        return {"both": below and above, "below": below, "above": above}[manner]

    def sample(self):
        """Uniform where both bounds are finite, else normal (shifted exponential on one side)."""
        lo, hi = self.low.astype(np.float64), self.high.astype(np.float64)
        out = np.empty(self.shape, dtype=np.float64)
        both, none = np.isfinite(lo) & np.isfinite(hi), ~np.isfinite(lo) & ~np.isfinite(hi)
        below, above = np.isfinite(lo) & ~np.isfinite(hi), ~np.isfinite(lo) & np.isfinite(hi)
        out[both] = self._rng.uniform(lo[both], hi[both])
        out[none] = self._rng.normal(size=int(none.sum()))
        out[below] = lo[below] + self._rng.exponential(size=int(below.sum()))
        out[above] = hi[above] - self._rng.exponential(size=int(above.sum()))
        return out.astype(self.dtype)

    def contains(self, x):
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (TypeError, ValueError):
                return False
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape and
                    np.all(x >= self.low) and np.all(x <= self.high))

    def __contains__(self, x):
        return self.contains(x)

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype and
                np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"
