"""Long signals drawn at screen resolution: min/max per pixel column.

A figure a few thousand pixels wide cannot show more than two values per pixel column
(the lowest and the highest), so a 100 km profile at 5 cm (2 million samples) is drawn
from its minimum and maximum in each of ``columns`` chainage bins: the same picture as
every sample (every peak and trough kept, unlike taking every k-th sample), at a cost
independent of the road's length.
"""

from __future__ import annotations

import numpy as np

__all__ = ["DEFAULT_COLUMNS", "minmax_decimate"]

DEFAULT_COLUMNS = 2000
"""Bins across a figure: more than the pixel columns of a report figure at 200 dpi."""


def minmax_decimate(x: np.ndarray, y: np.ndarray, columns: int = DEFAULT_COLUMNS) -> tuple[np.ndarray, np.ndarray]:
    """``(x, y)`` reduced to the minimum and maximum of ``y`` in each of ``columns`` bins.

    Parameters
    ----------
    x
        Increasing abscissa (e.g. chainage, m), ``(n,)``.
    y
        Values (any unit), ``(n,)``; NaN is ignored inside a bin (a bin of NaN gives NaN,
        so gaps stay gaps).
    columns
        Number of bins (pixel columns).

    Returns
    -------
    x, y
        At most ``2 columns`` points, in order along ``x``: each bin's two extremes at their
        own abscissae. Signals with at most ``2 columns`` samples are returned unchanged.

    Examples
    --------
    >>> xd, yd = minmax_decimate(np.arange(10_000.0), np.sin(np.arange(10_000.0)), columns=100)
    >>> xd.size, float(yd.max()) > 0.999
    (200, True)
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    n = y.size
    if n <= 2 * columns:
        return x, y
    per = int(np.ceil(n / columns))
    m = per * int(np.ceil(n / per))
    yy = np.full(m, np.nan)
    yy[:n] = y
    blocks = yy.reshape(-1, per)
    finite = np.isfinite(blocks)
    any_ok = finite.any(axis=1)
    lo = np.where(any_ok, np.argmin(np.where(finite, blocks, np.inf), axis=1), 0)
    hi = np.where(any_ok, np.argmax(np.where(finite, blocks, -np.inf), axis=1), 0)
    first, second = np.minimum(lo, hi), np.maximum(lo, hi)
    base = np.arange(blocks.shape[0]) * per
    idx = np.column_stack([base + first, base + second]).ravel()
    idx = np.minimum(idx, n - 1)
    yd = y[idx].copy()
    yd[np.repeat(~any_ok, 2)] = np.nan
    return x[idx], yd
