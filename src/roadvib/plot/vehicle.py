"""Figures of vehicle models: FRFs (the paper's Figures 5 and 7) and mode shapes.

matplotlib is imported inside the functions; each takes ``ax=None`` and returns the axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from roadvib.plot._common import axes_list, axes_or_new
from roadvib.vehicle.base import Mode, VehicleModel
from roadvib.vehicle.frf import FRF

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["plot_critical_speeds", "plot_frf", "plot_mode_shapes"]


def plot_frf(frf: FRF, *, outputs: Sequence[str] | None = None, speed_index: int | None = None,
             wheelbase_m: float | None = None, ax: Axes | None = None) -> Any:
    """|FRF| versus frequency (log-log), one line per output and speed.

    Parameters
    ----------
    frf
        Result of :meth:`VehicleModel.frf`.
    outputs
        Outputs to draw (default all).
    speed_index
        One speed only (default all speeds).
    wheelbase_m
        If given, mark the wheelbase-filter maxima ``k V / L`` (bounce) at the first speed.
    """
    ax = axes_or_new(ax, figsize=(7, 4))
    names = list(outputs or frf.outputs)
    ks = range(len(frf.speeds_m_s)) if speed_index is None else [speed_index]
    for k in ks:
        v = frf.speeds_m_s[k]
        for name in names:
            ax.loglog(frf.frequency_hz, frf.magnitude(name)[k],
                      label=f"{name.replace('_', ' ')} at {v * 3.6:.1f} km/h")
    if wheelbase_m:
        v = frf.speeds_m_s[next(iter(ks))]
        fk = v / wheelbase_m * np.arange(1, 50)
        for f in fk[fk <= frf.frequency_hz[-1]]:
            ax.axvline(f, color="0.8", lw=0.8, ls=":", zorder=0)
    ax.set_xlabel("frequency (Hz)")
    units = sorted({_pretty_unit(frf.unit(n)) for n in names})
    what = names[0].replace("_", " ") + " " if len(names) == 1 else ""
    ax.set_ylabel(f"|{what}{frf.kind}| ({', '.join(units)})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    return ax


def _pretty_unit(unit: str) -> str:
    """``((m)/m)/s²`` → ``(m/s²)/m``, ``(rad)/m`` → ``rad/m`` (FRF units for axis labels)."""
    import re

    m = re.fullmatch(r"\(\(([^()]+)\)/m\)/s²", unit)
    if m:
        return f"({m.group(1)}/s²)/m"
    m = re.fullmatch(r"\(([^()]+)\)/m", unit)
    return f"{m.group(1)}/m" if m else unit


def plot_mode_shapes(vehicle: VehicleModel, modes: Sequence[Mode] | None = None, *, ax: Axes | Sequence[Axes] | None = None) -> Any:
    """A small side-view drawing of a half car in each mode (real part of the shape).

    The body is drawn as a bar between the axles, the wheels as dots, in the undeformed
    (grey) and displaced (colour) positions. Works for models with DOFs ``z1, z2, z3, theta``
    (half car); other models get a bar chart of shape magnitudes.
    """
    import matplotlib.pyplot as plt

    modes = list(modes if modes is not None else vehicle.modes())
    axs: Sequence[Axes]
    if ax is None:
        _, grid = plt.subplots(1, len(modes), figsize=(2.6 * len(modes), 2.4), squeeze=False)
        axs = list(grid[0])
    else:
        axs = axes_list(ax)
    is_half = tuple(vehicle.dof_names) == ("z1", "z2", "z3", "theta")
    for a, m in zip(axs, modes, strict=False):
        s = m.shape.real
        if is_half:
            b = vehicle.params.cg_to_front_axle_m
            c = vehicle.params.cg_to_rear_axle_m
            scale = 0.4 / max(1e-12, max(abs(s[0]), abs(s[1]), abs(s[2] + b * s[3]), abs(s[2] - c * s[3])))
            xs = np.array([-c, b])
            body0 = np.array([1.0, 1.0])
            body = body0 + scale * (s[2] + xs * s[3])
            a.plot(xs, body0, color="0.75", lw=3)
            a.plot(xs, body, color="C0", lw=3)
            a.plot([0], [1.0 + scale * s[2]], "o", color="C0", ms=4)
            for x, z, i in ((b, s[0], 0), (-c, s[1], 1)):
                a.plot([x], [0.3], "o", color="0.75", ms=9)
                a.plot([x], [0.3 + scale * z], "o", color="C3", ms=9)
                a.plot([x, x], [0.3 + scale * z, body[1 - i]], color="C2", lw=1)
            a.set_xlim(-c - 0.6, b + 0.6)
            a.set_ylim(-0.3, 1.6)
            a.set_xticks([])
            a.set_yticks([])
            a.text(b + 0.5, -0.2, "front →", ha="right", fontsize=7)
        else:
            a.bar(range(len(s)), np.abs(m.shape))
            a.set_xticks(range(len(s)), vehicle.dof_names, rotation=90, fontsize=7)
        a.set_title(f"{m.label}\n{m.undamped_hz:.2f} Hz, ζ={m.damping_ratio:.3f}", fontsize=8)
    return axs


def plot_critical_speeds(vehicle: VehicleModel, design_speed_m_s: float | None = None, *,
                         speed_range_m_s: tuple[float, float] = (20 / 3.6, 140 / 3.6),
                         f_range_hz: tuple[float, float] = (0.5, 20.0), max_order: int = 10,
                         ax: Axes | None = None) -> Any:
    """Critical speeds as a figure: frequency of the wheelbase-filter maxima against speed.

    Bounce-filter maxima ``f = k V/L`` (solid) and pitch-filter maxima ``f = (k + ½) V/L``
    (dashed) fan out from the origin; the modes are horizontal lines; where a fan line
    crosses a mode is a critical speed (:func:`roadvib.response.critical.critical_speeds`, marked).

    Parameters
    ----------
    vehicle
        A vehicle with two or more axles.
    design_speed_m_s
        Speed to mark, m/s.
    speed_range_m_s
        Speed axis, m/s (drawn in km/h).
    f_range_hz
        Frequency axis, Hz (log).
    max_order
        Largest order ``k`` drawn.
    """
    from roadvib.response.critical import critical_speeds, wheelbase_m

    ax = axes_or_new(ax, figsize=(8, 4.2), layout="constrained")
    L = wheelbase_m(vehicle)
    v = np.linspace(*speed_range_m_s, 200)
    if L:
        for k in range(1, max_order + 1):
            ax.plot(v * 3.6, k * v / L, color="tab:blue", lw=0.8, label="bounce filter maxima k V/L" if k == 1 else None)
        for k in range(max_order + 1):
            ax.plot(v * 3.6, (k + 0.5) * v / L, color="tab:orange", lw=0.8, ls="--",
                    label="pitch filter maxima (k + ½) V/L" if k == 0 else None)
    last = -np.inf
    right = False
    for m in sorted(vehicle.modes(), key=lambda m: m.undamped_hz):
        if f_range_hz[0] <= m.undamped_hz <= f_range_hz[1]:
            ax.axhline(m.undamped_hz, color="0.35", lw=1.2)
            right = (not right) if m.undamped_hz < 1.15 * last else False  # close modes: other side
            last = m.undamped_hz
            x0 = (speed_range_m_s[1] if right else speed_range_m_s[0]) * 3.6
            ax.annotate(f"{m.label} {m.undamped_hz:.2f} Hz", (x0, m.undamped_hz), xytext=(-2 if right else 2, 2),
                        textcoords="offset points", fontsize="small", color="0.25",
                        ha="right" if right else "left",
                        bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8, "pad": 1})
    crit = [c for c in critical_speeds(vehicle, speed_range_m_s=speed_range_m_s, max_order=max_order)
            if f_range_hz[0] <= c.frequency_hz <= f_range_hz[1]]
    if crit:
        ax.plot([c.speed_m_s * 3.6 for c in crit], [c.frequency_hz for c in crit], "ko", ms=4,
                label="critical speed")
    if design_speed_m_s is not None:
        ax.axvline(design_speed_m_s * 3.6, color="tab:red", lw=1.5, label=f"design speed {design_speed_m_s * 3.6:.0f} km/h")
    ax.set_yscale("log")
    ax.set_xlim(speed_range_m_s[0] * 3.6, speed_range_m_s[1] * 3.6)
    ax.set_ylim(*f_range_hz)
    ax.set_xlabel("Speed (km/h)")
    ax.set_ylabel("Frequency (Hz)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small", loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, frameon=False)
    return ax
