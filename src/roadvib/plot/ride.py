"""Plots of ride-quality analyses along chainage (matplotlib imported lazily).

Every function takes ``ax=None`` (a new figure when ``None``) and returns the
:class:`matplotlib.figure.Figure` drawn into.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from roadvib.plot._common import axes_or_new

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from roadvib.road.localized import LocalizedRoughness
    from roadvib.road.straightedge import StraightedgeResult

__all__ = ["plot_localized", "plot_straightedge"]


def plot_localized(result: LocalizedRoughness, *, ax: Axes | None = None) -> Any:
    """Continuous IRI (m/km) along chainage (m), the threshold and the events shaded.

    Parameters
    ----------
    result
        Result of :func:`roadvib.road.localized.localized_roughness`.
    ax
        Matplotlib axes to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ax = axes_or_new(ax, figsize=(8.0, 3.5), layout="constrained", pyplot=False)
    ax.plot(result.position_m, result.iri_m_per_km, lw=0.9,
            label=f"continuous IRI, {result.base_m:g} m base ({result.track})")
    ax.axhline(result.threshold_m_per_km, color="C3", lw=1.0, ls="--",
               label=f"threshold {result.threshold_m_per_km:g} m/km")
    for i, e in enumerate(result.events):
        ax.axvspan(e.start_m, e.end_m, color="C3", alpha=0.15, lw=0,
                   label="above threshold" if i == 0 else None)
    ax.set_xlabel("chainage (m)")
    ax.set_ylabel("IRI (m/km)")
    ax.set_title(f"Localized roughness: {len(result.events)} events")
    ax.legend(loc="upper right", fontsize="small")
    return ax.figure


def plot_straightedge(result: StraightedgeResult, *, ax: Axes | None = None) -> Any:
    """Straightedge deviation (mm) along chainage (m) with the ± threshold.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ax = axes_or_new(ax, figsize=(8.0, 3.5), layout="constrained", pyplot=False)
    ax.plot(result.position_m, 1000 * result.deviation_m, lw=0.9,
            label=f"{result.length_m:g} m straightedge ({result.track})")
    for s in (1, -1):
        ax.axhline(s * 1000 * result.threshold_m, color="C3", lw=1.0, ls="--")
    ax.set_xlabel("chainage (m)")
    ax.set_ylabel("deviation (mm)")
    ax.set_title(f"Rolling straightedge: {len(result.deviations)} deviations over "
                 f"{1000 * result.threshold_m:g} mm")
    ax.legend(loc="upper right", fontsize="small")
    return ax.figure
