"""What every plot module shares: the axes to draw into."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from roadvib.vocab import FigureLayout

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["axes_list", "axes_or_new"]


def axes_or_new(ax: Axes | Sequence[Axes] | None, *, figsize: tuple[float, float] | None = None, layout: FigureLayout | None = None,
                rows: int = 1, pyplot: bool = True) -> Any:
    """``ax`` itself, or new axes on a new figure when ``ax`` is ``None``.

    Parameters
    ----------
    ax
        Axes (or sequence of axes) given by the caller, returned unchanged; ``None`` for new ones.
    figsize
        Size of the new figure, inches (default: matplotlib's).
    layout
        Layout engine of the new figure (``"constrained"``; default: matplotlib's).
    rows
        Axes stacked in one column: one gives an ``Axes``, more a list of them.
    pyplot
        Create the figure through ``matplotlib.pyplot`` (shown by ``plt.show()``); ``False``
        makes a bare :class:`matplotlib.figure.Figure` that pyplot does not keep alive.

    Returns
    -------
    matplotlib.axes.Axes or list of matplotlib.axes.Axes
    """
    if ax is not None:
        return ax
    if pyplot:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=figsize, layout=layout)
    else:
        from matplotlib.figure import Figure

        fig = Figure(figsize=figsize, layout=layout)
    a = fig.subplots(rows, 1)
    return a if rows == 1 else list(a)


def axes_list(ax: Axes | Sequence[Axes]) -> list[Axes]:
    """Given axes as a flat list: a sequence or array of axes in order, one axes as a list of one."""
    import numpy as np

    if isinstance(ax, (Sequence, np.ndarray)):
        return list(np.ravel(np.asarray(ax, dtype=object)))
    return [ax]
