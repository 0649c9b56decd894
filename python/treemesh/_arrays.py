"""numpy inputs as the C++ side takes them: C-contiguous float64 coordinates and int64 indices
of the right shape; a wrong shape or a non-integer index array is a treemesh.InputError."""
import numpy as np

from . import _core


def coords(a, name, dims):
    """A (n, d) float64 array with d in `dims` (a tuple of allowed column counts)."""
    x = np.ascontiguousarray(a, dtype=np.float64)
    if x.ndim != 2 or x.shape[1] not in dims:
        want = " or ".join(str(d) for d in dims)
        raise _core.InputError(f"{name} must be an (n, {want}) array, not of shape {x.shape}")
    return x


def indices(a, name, cols):
    """A (m, cols) int64 array of integer indices (an empty input gives shape (0, cols))."""
    x = np.asarray(a)
    if x.size == 0:
        return np.zeros((0, cols), dtype=np.int64)
    if not np.issubdtype(x.dtype, np.integer):
        if np.issubdtype(x.dtype, np.floating) and np.all(np.isfinite(x)) and np.all(x == np.round(x)):
            x = x.astype(np.int64)
        else:
            raise _core.InputError(f"{name} must hold integer vertex indices, not {x.dtype}")
    x = np.ascontiguousarray(x, dtype=np.int64)
    if x.ndim != 2 or x.shape[1] != cols:
        raise _core.InputError(f"{name} must be an (m, {cols}) array, not of shape {x.shape}")
    return x


def ints(a, name, n):
    """A length-n int64 vector."""
    x = np.ascontiguousarray(a, dtype=np.int64).reshape(-1)
    if x.shape[0] != n:
        raise _core.InputError(f"{name} has {x.shape[0]} entries, expected {n}")
    return x


def optional(a, f, *args):
    return None if a is None else f(a, *args)
