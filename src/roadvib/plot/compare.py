"""Figure of a profile comparison: the aligned IRI-filtered runs (Karamihas; AASHTO R 56).

matplotlib is imported inside the function; it takes ``ax=None`` and returns the Figure.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from roadvib.plot._common import axes_or_new

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from roadvib.profilometer.compare import ProfileComparison

__all__ = ["plot_comparison"]


def plot_comparison(result: ProfileComparison, *, ax: Axes | None = None, max_points: int = 20000) -> Any:
    """IRI-filtered slope (mm/m) of every run along chainage, each shifted by its found
    offset onto the reference (or onto the first run without one), with the ratings in
    the title and legend.

    Parameters
    ----------
    result
        A :class:`roadvib.profilometer.compare.ProfileComparison`.
    ax
        Axes to draw into; a new Figure when ``None``.
    max_points
        At most this many points per line are drawn (decimated).

    Returns
    -------
    matplotlib.figure.Figure
    """
    ax = axes_or_new(ax, figsize=(9, 3.4), layout="constrained", pyplot=False)
    fig = ax.figure
    n = len(result.names)
    has_ref = result.reference_name is not None
    for i in range(n):
        x, f = result.chainage_m[i], result.filtered[i]
        if result.accuracy_offsets_m is not None and result.accuracy_runs is not None:
            shift, label = result.accuracy_offsets_m[i], f"{result.names[i]} (ρ={result.accuracy_runs[i]:.3f})"
        else:
            shift = result.pair_offsets_m[0, i]
            label = result.names[i] + ("" if i == 0 else f" (ρ={result.pairwise[0, i]:.3f} vs 1st)")
        step = max(1, f.size // max_points)
        ax.plot((x - shift)[::step], f[::step] * 1e3, lw=0.6, label=label)
    if has_ref:
        x, f = result.chainage_m[-1], result.filtered[-1]
        step = max(1, f.size // max_points)
        ax.plot(x[::step], f[::step] * 1e3, lw=0.9, color="k", alpha=0.7,
                label=f"{result.reference_name} (reference)")
    parts = []
    if result.repeatability is not None:
        parts.append(f"repeatability {result.repeatability:.3f} (min {result.repeatability_min:g})")
    if result.accuracy is not None:
        parts.append(f"accuracy {result.accuracy:.3f} (min {result.accuracy_min:g})")
    ax.set_title(f"IRI-filtered profiles, track {result.track}: " + ", ".join(parts)
                 + (" — passed" if result.passed else " — FAILED"), fontsize=9)
    ax.set_xlabel("chainage, aligned (m)")
    ax.set_ylabel("IRI-filtered slope (mm/m)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    lim = max(float(np.max(np.abs(f))) for f in result.filtered) * 1e3
    if np.isfinite(lim) and lim > 0:
        ax.set_ylim(-1.15 * lim, 1.15 * lim)
    return fig
