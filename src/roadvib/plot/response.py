"""Plots of spectral responses and repair locations (matplotlib, imported lazily).

Every function takes ``ax=None`` (a new figure when None) and returns the axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from roadvib.plot._common import axes_or_new

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from roadvib.decisions.locate import LocateResult
    from roadvib.response.spectral import Response
    from roadvib.vehicle.base import Mode

__all__ = ["COMFORT_BAND_HZ", "ROUNDOFF", "plot_locate", "plot_response_psd", "plot_rms_vs_speed",
           "quantity_label"]


COMFORT_BAND_HZ: tuple[float, float] = (0.5, 20.0)
"""Default frequency range of response PSD plots, Hz (the paper's Figure 23; ISO 2631-1
comfort content)."""

ROUNDOFF = 1e-10
"""PSD values below this fraction of a curve's maximum are round-off and not drawn."""


def quantity_label(output: str, unit: str, *, psd: bool = False) -> str:
    """Axis label with its unit, e.g. ``"Heave acceleration PSD ((m/s²)²/Hz)"``.

    Parameters
    ----------
    output
        Output name (``"heave_acceleration"``).
    unit
        SI unit of the signal (``"m/s²"``).
    psd
        Label the PSD of the output (unit²/Hz) instead of the output.
    """
    name = output.replace("_", " ").capitalize()
    u = unit.replace("^2", "²")
    if psd:
        squared = f"({u})²" if any(c in u for c in "/²·*") else f"{u}²"
        return f"{name} PSD ({squared}/Hz)" if u and u != "1" else f"{name} PSD (1/Hz)"
    return f"{name} ({u})" if u and u != "1" else f"{name} (-)"


def plot_response_psd(resp: Response, outputs: Sequence[str] = ("heave_acceleration",),
                      *, speed_index: int = 0, ax: Axes | None = None, modes: Sequence[Mode] = (),
                      f_range: tuple[float, float] | None = COMFORT_BAND_HZ) -> Any:
    """Response PSD against frequency (log-log) at one speed, like the paper's Figure 23.

    Parameters
    ----------
    resp
        A :class:`roadvib.response.spectral.Response` with its PSD.
    outputs
        Outputs to draw (unit²/Hz); all must share one unit (one quantity per axis).
    speed_index
        Speed of the sweep to draw.
    ax
        Axes (a new figure when None).
    modes
        Optional :class:`~roadvib.vehicle.base.Mode` list: dashed lines at their frequencies.
    f_range
        Frequency range drawn, Hz (default the comfort band 0.5–20 Hz; ``None`` the whole
        band of the speed). Values below :data:`ROUNDOFF` × the curve's maximum are left out.

    Returns
    -------
    matplotlib.axes.Axes
    """
    from roadvib.errors import ParameterError

    ax = axes_or_new(ax, figsize=(7, 4), layout="constrained")
    units = {resp.unit(o) for o in outputs}
    if len(units) > 1:
        raise ParameterError("outputs", f"one unit per axis: {', '.join(outputs)} have {', '.join(sorted(units))}")
    sel = resp.weights[speed_index] > 0
    if f_range is not None:
        sel &= (resp.frequency_hz >= f_range[0]) & (resp.frequency_hz <= f_range[1])
    f = resp.frequency_hz[sel]
    if resp.psd is None:
        raise ParameterError("resp", "the response was computed without its PSD (keep_psd=False)")
    for o in outputs:
        g = np.asarray(resp.psd[resp.index(o), speed_index, sel], dtype=float).copy()
        g[g <= ROUNDOFF * (g.max() if g.size else 0.0)] = np.nan
        ax.loglog(f, g, label=o.replace("_", " "))
    lo, hi = (f[0], f[-1]) if f.size else (0.0, np.inf)
    for m in modes:
        if lo <= m.undamped_hz <= hi:
            ax.axvline(m.undamped_hz, ls="--", lw=0.8, color="grey")
    ax.set_xlabel("Frequency (Hz)")
    o0 = outputs[0]
    ax.set_ylabel(quantity_label(o0 if len(outputs) == 1 else "response", resp.unit(o0), psd=True))
    ax.set_title(f"{resp.speeds_m_s[speed_index] * 3.6:.4g} km/h, {o0.replace('_', ' ')}"
                 if len(outputs) == 1 else f"{resp.speeds_m_s[speed_index] * 3.6:.4g} km/h",
                 fontsize="medium")
    if len(outputs) > 1:
        ax.legend(fontsize="small", loc="best")
    return ax


def plot_rms_vs_speed(resp: Response, outputs: Sequence[str] = ("heave_acceleration",), *, ax: Axes | None = None) -> Any:
    """Band-limited RMS against speed (km/h) from a speed sweep.

    One unit per axis: outputs in a second unit go on a second y axis (``ax.twinx()``),
    coloured and labelled as such. Returns the axes (the first one).
    """
    ax = axes_or_new(ax, figsize=(7, 4), layout="constrained")
    kmh = np.asarray(resp.speeds_m_s) * 3.6
    units: list[str] = []
    for o in outputs:
        if resp.unit(o) not in units:
            units.append(resp.unit(o))
    axes = [ax] + ([ax.twinx()] if len(units) > 1 else [])
    handles = []
    for k, o in enumerate(outputs):
        j = min(units.index(resp.unit(o)), len(axes) - 1)
        (h,) = axes[j].plot(kmh, resp.rms[resp.index(o)], marker="o", ms=3, color=f"C{k}",
                            label=f"{o.replace('_', ' ')} ({resp.unit(o)})")
        handles.append(h)
    for j, a in enumerate(axes):
        names = [o for o in outputs if resp.unit(o) == units[j]]
        label = quantity_label(names[0], units[j]) if len(names) == 1 else f"RMS ({units[j]})"
        a.set_ylabel("RMS " + label[0].lower() + label[1:] if len(names) == 1 else label)
        if len(axes) > 1:
            a.yaxis.label.set_color(f"C{outputs.index(names[0])}")
        if a.get_yscale() == "linear":  # given log axes (e.g. a PSD's) keep their own limits
            a.set_ylim(bottom=0)
    ax.set_xlabel("Speed (km/h)")
    ax.legend(handles=handles, fontsize="small", loc="upper left")
    return ax


def plot_locate(result: LocateResult, *, ax: Axes | None = None) -> Any:
    """Window score along the road with the flagged sections shaded (a locate strip)."""
    ax = axes_or_new(ax, figsize=(7, 4), layout="constrained")
    x = np.asarray(result.window_start_m) + result.window_m / 2
    ax.plot(x, result.window_score, marker=".", label="window score")
    ax.axhline(1.0, ls="--", color="grey", lw=0.8)
    for i, s in enumerate(result.sections):
        ax.axvspan(s.start_m, s.end_m, color="tab:red", alpha=0.2)
        ax.text(0.5 * (s.start_m + s.end_m), ax.get_ylim()[1] * 0.95, f"#{i + 1}\n{s.dominant_wavelength_m:.0f} m",
                ha="center", va="top", fontsize="small")
    ax.set_xlabel("chainage (m)")
    ax.set_ylabel(f"score (1 = {result.reference_m_s2:.3g} m/s²)")
    return ax
