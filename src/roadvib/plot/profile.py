"""Figures of road profiles: elevation per track with segment IRI and condition classes.

matplotlib is imported inside the functions; each takes ``ax=None`` and returns the axes.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from roadvib.plot._common import axes_or_new
from roadvib.profile import Profile

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from roadvib.road.roughness import IRISegments

__all__ = ["band_passed", "plot_profile", "plot_profile_band"]

CLASS_COLOURS = {"good": "#2e7d32", "fair": "#c77700", "poor": "#b3261e"}


def plot_profile(profile: Profile, iri: IRISegments | None = None, *, ax: Axes | None = None) -> Any:
    """Elevation (mm, least-squares line — offset and grade — removed) of every track
    along chainage; with ``iri`` (an
    :class:`~roadvib.road.roughness.IRISegments`), the mean segment IRI as steps on a second
    axis, coloured by FHWA condition class.

    Returns the elevation axes (or the pair ``(ax, ax_iri)`` when ``iri`` is given).
    """
    ax = axes_or_new(ax, figsize=(9, 3.2))
    from roadvib.plot.decimate import minmax_decimate

    x = profile.distance
    for i, name in enumerate(profile.track_names):
        z = profile.elevation[i]
        ok = np.isfinite(z)
        line = np.polyval(np.polyfit(x[ok], z[ok], 1), x)  # grade is not roughness
        ax.plot(*minmax_decimate(x, (z - line) * 1e3), lw=0.6, label=name)
    ax.set_xlabel("chainage (m)")
    ax.set_ylabel("elevation − grade line (mm)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    if iri is None:
        return ax
    ax2 = ax.twinx()
    mri = iri.mri_m_per_km
    classes = iri.classify()[0] if iri.iri_m_per_km.shape[0] == 1 else _classes_of(mri)
    for s, e, v, c in zip(iri.start_m, iri.end_m, mri, classes, strict=True):
        ax2.plot([s, e], [v, v], color=CLASS_COLOURS.get(str(c).lower(), "0.5"), lw=2)
    ax2.set_ylabel("segment IRI (m/km)")
    ax2.set_ylim(0, max(3.0, float(np.nanmax(mri)) * 1.15))
    return ax, ax2


def _classes_of(values: np.ndarray) -> np.ndarray:
    from roadvib.road.roughness import classify_iri

    return np.asarray(classify_iri(np.asarray(values)))


def band_passed(profile: Profile, band_m: tuple[float, float] = (10.0, 100.0)) -> np.ndarray:
    """Elevation of every track keeping only waves between ``band_m`` (m, short, long).

    A zero-phase 4th-order Butterworth band-pass in distance (``scipy.signal.sosfiltfilt``,
    odd extension at the ends, so the record's ends do not ring), applied to the elevation
    minus its least-squares line. Returns m, shape ``(n_tracks, n_samples)``.
    """
    from scipy.signal import butter, sosfiltfilt

    from roadvib.errors import ParameterError

    lo, hi = (float(b) for b in band_m)
    if not 0 < lo < hi:
        raise ParameterError("band_m", f"need 0 < shortest < longest wavelength (m), got {band_m!r}")
    nyq = 0.5 / profile.dx
    if 1.0 / lo >= nyq:
        raise ParameterError("band_m", f"shortest wavelength {lo:g} m is below twice the spacing")
    sos = butter(4, [1.0 / hi, 1.0 / lo], btype="bandpass", fs=1.0 / profile.dx, output="sos")
    x = profile.distance
    out = np.empty_like(profile.elevation, dtype=float)
    for i, z in enumerate(profile.elevation):
        r = z - np.polyval(np.polyfit(x, z, 1), x)
        out[i] = sosfiltfilt(sos, r, padlen=min(r.size - 1, int(3 * hi / profile.dx)))
    return out


def plot_profile_band(profile: Profile, band_m: tuple[float, float] = (10.0, 100.0), *,
                      ax: Axes | None = None) -> Any:
    """Elevation (mm) of the waves between ``band_m`` (m) along chainage: the view of the
    paper's Figure 15, where an undulation hidden under longer waves shows."""
    ax = axes_or_new(ax, figsize=(9, 2.6), layout="constrained")
    zb = band_passed(profile, band_m)
    for i, name in enumerate(profile.track_names):
        ax.plot(profile.distance, zb[i] * 1e3, lw=0.8, label=name)
    ax.set_xlabel("chainage (m)")
    ax.set_ylabel(f"elevation, waves {band_m[0]:g}–{band_m[1]:g} m (mm)")
    ax.grid(True, alpha=0.3)
    if profile.n_tracks > 1:
        ax.legend(fontsize=7, loc="upper left")
    return ax
