"""The steady state of a model too large for a dense Jacobian (its arrays kept whole): Newton's
method on the Jacobian of differences taken a group of columns at a time (columns that share
no row moved together, so that a stencil of seven neighbours needs about seven derivatives,
not one a state), solved as a sparse system."""

from __future__ import annotations

import numpy as np

from ..errors import ModelError

# Newton's steps at most before the steady state counts as not found
MAX_STEPS = 50


def column_groups(pattern) -> np.ndarray:
    """The group of each column of `pattern` (a scipy sparse matrix), greedily: a column joins
    the first group none of whose columns shares a row with it."""
    columns = pattern.tocsc()
    taken: list[np.ndarray] = []  # each group's rows
    group = np.empty(columns.shape[1], dtype=np.int64)
    for j in range(columns.shape[1]):
        rows = columns.indices[columns.indptr[j]:columns.indptr[j + 1]]
        for g, used in enumerate(taken):
            if not used[rows].any():
                break
        else:
            g = len(taken)
            taken.append(np.zeros(columns.shape[0], dtype=bool))
        taken[g][rows] = True
        group[j] = g
    return group


def jacobian_of_differences(rhs, t, x, f0, entries, group, scale):
    """d rhs/dx at x (one member, a column (n, 1)) on the pattern's `entries` (scipy's COO
    form), one difference a group."""
    from scipy.sparse import csc_matrix  # deferred: only a large steady state needs it

    h = 1e-7 * np.maximum(np.abs(x[:, 0]), scale)
    moved = np.empty((x.shape[0], group.max() + 1 if group.size else 0))
    for g in range(moved.shape[1]):
        members = group == g
        shifted = x.copy()
        shifted[members, 0] += h[members]
        moved[:, g] = np.ravel(rhs(t, shifted)) - f0
    values = moved[entries.row, group[entries.col]] / h[entries.col]
    return csc_matrix((values, (entries.row, entries.col)), shape=entries.shape)


def sparse_steady(rhs, x0, t, names, atol, pattern):
    """der(x) = 0 from x0 (n, batch), member by member, by Newton on the sparse Jacobian: a
    state has settled when its step is below a thousandth of atol (as the dense Newton)."""
    from scipy.sparse.linalg import spsolve  # deferred: only a large steady state needs it

    group, entries = column_groups(pattern), pattern.tocoo()
    out = np.array(x0, dtype=float)
    for k in range(out.shape[1]):
        x = out[:, k:k + 1].copy()
        scale = np.maximum(np.abs(x[:, 0]), 1e-8)
        for _ in range(MAX_STEPS):
            f0 = np.ravel(rhs(t, x))
            if not np.all(np.isfinite(f0)):
                raise ModelError("init = steady: no steady state found: the derivatives are "
                                 "not finite on the way", None, t, k)
            step = spsolve(jacobian_of_differences(rhs, t, x, f0, entries, group, scale), f0)
            if not np.all(np.isfinite(step)):
                raise ModelError("init = steady: no steady state found: the Jacobian of the "
                                 "derivatives is singular", None, t, k)
            x[:, 0] -= step
            # (the relative part: the round-off of a solve that a large system's steps reach)
            if np.all(np.abs(step) <= 1e-3 * atol + 1e-9 * np.abs(x[:, 0])):
                break
        else:
            worst = np.argsort(-np.abs(f0))[:3]
            raise ModelError(
                f"init = steady: no steady state found: Newton's method did not settle in "
                f"{MAX_STEPS} steps; the derivatives farthest from 0: "
                + ", ".join(f"der({names[i]}) = {f0[i]:.6g}" for i in worst), None, t, k)
        out[:, k] = x[:, 0]
    return out
