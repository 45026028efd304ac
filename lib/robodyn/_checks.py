"""Input checks shared by every public function: one place that turns bad input into a clear ValueError.

Each checker takes the argument's name (the book's symbol, as the caller wrote it) so the message can say
"theta has shape (2,), expected (3,)" rather than a numpy broadcasting error deep inside an algorithm.
"""

from __future__ import annotations

import numpy as np

# One place for the numerical tolerances used by model validation.
RIGID_TOL = 1e-6  # orthonormality of rotations, form of homogeneous transforms
SCREW_TOL = 1e-9  # w . v = 0 for revolute axes, zero tests for w and v
INERTIA_TOL = 1e-9  # symmetry, positive semi-definiteness, triangle inequality (relative)


def _shape_str(shape) -> str:
    return "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"


def as_array(name: str, x, *, dtype=float) -> np.ndarray:
    """x as a float array (integers promoted, never truncated); objects numpy cannot read are rejected."""
    if x is None:
        raise ValueError(f"{name} is None, expected an array of numbers")
    try:
        a = np.asarray(x, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} could not be read as an array of numbers ({exc})") from None
    return a


def finite(name: str, a: np.ndarray) -> np.ndarray:
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains NaN or infinite values")
    return a


def fixed(name: str, x, shape: tuple[int, ...], hint: str = "") -> np.ndarray:
    """An array of exactly this shape, finite."""
    a = as_array(name, x)
    if a.shape != tuple(shape):
        extra = f"; {hint}" if hint else ""
        raise ValueError(f"{name} has shape {_shape_str(a.shape)}, expected {_shape_str(shape)}{extra}")
    return finite(name, a)


def trailing(name: str, x, tail: tuple[int, ...], hint: str = "") -> np.ndarray:
    """An array whose last dimensions are `tail` (any leading batch dimensions), finite."""
    a = as_array(name, x)
    k = len(tail)
    if a.ndim < k or a.shape[a.ndim - k:] != tuple(tail):
        want = "(..., " + ", ".join(str(t) for t in tail) + ")" if k else "()"
        extra = f"; {hint}" if hint else ""
        raise ValueError(f"{name} has shape {_shape_str(a.shape)}, expected {want}{extra}")
    return finite(name, a)


def states(n: int, **named) -> tuple[tuple[int, ...], list[np.ndarray]]:
    """Joint-space state arguments (theta, dtheta, ...): each (n,) or (..., n); batch dimensions broadcast.

    Returns the common batch shape and the arrays broadcast to batch + (n,), in the order given.
    """
    arrays = []
    for name, x in named.items():
        a = x if type(x) is np.ndarray and x.dtype == np.float64 else as_array(name, x)
        if a.ndim == 0 and n == 1:
            a = a.reshape(1)
        if a.ndim == 0 or a.shape[-1] != n:
            raise ValueError(
                f"{name} has shape {_shape_str(a.shape)}, expected ({n},) or (N, {n}) for this {n}-joint chain"
            )
        if not np.isfinite(a).all():
            raise ValueError(f"{name} contains NaN or infinite values")
        arrays.append(a)
    shape = arrays[0].shape
    if all(a.shape == shape for a in arrays):
        return shape[:-1], arrays
    try:
        batch = np.broadcast_shapes(*(a.shape[:-1] for a in arrays))
    except ValueError:
        shapes = ", ".join(f"{k} {_shape_str(a.shape)}" for k, a in zip(named, arrays, strict=True))
        raise ValueError(f"batch dimensions do not match: {shapes}") from None
    return batch, [np.broadcast_to(a, batch + (n,)) for a in arrays]


def gravity(g, default) -> np.ndarray:
    if g is None:
        return default
    return fixed("g", g, (3,), "the gravity vector in the base frame, e.g. (0, 0, -9.81)")


def wrench(name: str, F, batch: tuple[int, ...]) -> np.ndarray | None:
    """A wrench [m; f]: (6,) or batch + (6,). None means zero."""
    if F is None:
        return None
    a = as_array(name, F)
    if a.ndim == 0 or a.shape[-1] != 6:
        raise ValueError(
            f"{name} has shape {_shape_str(a.shape)}, expected (6,): a wrench [m; f] (moment then force)"
        )
    finite(name, a)
    try:
        return np.broadcast_to(a, batch + (6,))
    except ValueError:
        raise ValueError(f"{name} has shape {_shape_str(a.shape)}, which does not match the batch {batch}") from None


def choice(name: str, value, options) -> str:
    if value not in options:
        raise ValueError(f"{name}={value!r} is not known; expected one of {', '.join(map(repr, options))}")
    return value
