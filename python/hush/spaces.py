"""Plain descriptions of observation and action spaces, in the shape of
Gymnasium's ``Box`` and ``Discrete`` without depending on Gymnasium."""

import numpy as np


class Box:
    """Arrays of ``shape`` and ``dtype`` with ``low <= x <= high`` element-wise."""

    def __init__(self, low, high, shape, dtype):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()

    def contains(self, x):
        """Whether ``x`` is an array of this space."""
        x = np.asarray(x)
        return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

    def sample(self, rng=None):
        """A uniform draw (bounded axes; unbounded ones from a standard normal)."""
        rng = np.random.default_rng(rng)
        finite = np.isfinite(self.low) & np.isfinite(self.high)
        x = rng.standard_normal(self.shape)
        x[finite] = rng.uniform(self.low[finite], self.high[finite])
        return x.astype(self.dtype)

    def __contains__(self, x):
        return self.contains(x)

    def __repr__(self):
        return f"Box(shape={self.shape}, dtype={self.dtype.name})"


class Discrete:
    """The integers 0, ..., n - 1."""

    def __init__(self, n):
        self.n = int(n)
        self.shape = ()
        self.dtype = np.dtype(np.int64)

    def contains(self, x):
        """Whether ``x`` is an integer of this space."""
        return isinstance(x, (int, np.integer)) and 0 <= int(x) < self.n

    def sample(self, rng=None):
        """A uniform draw."""
        return int(np.random.default_rng(rng).integers(self.n))

    def __contains__(self, x):
        return self.contains(x)

    def __repr__(self):
        return f"Discrete({self.n})"
