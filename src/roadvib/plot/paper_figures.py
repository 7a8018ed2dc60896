"""The figures of Barbosa (2012) rebuilt one by one from the library (:func:`paper_figure`).

Each figure is computed, never hard-coded: :func:`paper_figure_data` returns the arrays
drawn (SI units; the plots show mm and km/h), and :func:`paper_figure` draws them.

=====  =====================================================================================
 No.   What (paper caption; how it is rebuilt)
=====  =====================================================================================
 5     Inertance FRFs of body heave and pitch at 7.1 m/s (25.6 km/h), with the wheelbase
       filters ``|cos(π f L/V)|`` and ``|sin(π f L/V)|`` (the paper's car, ``barbosa2012``).
 7     The same at 33.3 m/s (120 km/h).
 13    Elevation of the 2000 m asphalt highway: the paper's data are not published; rebuilt
       as an ISO 8608 class A road with a 0.85 m short-wave content (0.5 mm amplitude).
 15    Elevation of the 500 m road with the 34 m undulation between 100 and 300 m
       (:func:`roadvib.profile.generate.paper_undulating_road`), with the 20–60 m waves below.
 17    Elevation PSD (wavelengths 0.5–100 m, to show the 0.85 m content) of the rebuilt
       highway of Figure 13.
 19    Elevation PSD (wavelengths 0.5–100 m) of the undulating road of Figure 15.
 23    Response PSDs of body heave and pitch acceleration at 120 km/h on the undulating road,
       over the comfort band 0.5–20 Hz.
=====  =====================================================================================

References
----------
.. [1] Barbosa, R. S. (2012). Vehicle dynamic response due to pavement roughness.
       J. Braz. Soc. Mech. Sci. & Eng. (Figures 5, 7, 13, 15, 17, 19, 23).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from roadvib.errors import ParameterError

__all__ = ["PAPER_FIGURES", "paper_figure", "paper_figure_data", "paper_highway"]

PAPER_FIGURES: dict[int, str] = {
    5: "Vehicle inertance frequency response at 7.1 m/s (25.6 km/h)",
    7: "Vehicle inertance frequency response at 33.3 m/s (120 km/h)",
    13: "Highway vertical elevation (asphalt, 2000 m, rebuilt)",
    15: "Road elevation with undulation (0.5 km long)",
    17: "Elevation PSD of the long section of highway (2000 m, rebuilt)",
    19: "Elevation PSD of the road with undulation (500 m)",
    23: "Vehicle response PSD on the road with undulation at 120 km/h",
}
"""Figure number → caption."""

_SPEEDS = {5: 7.1, 7: 33.3}
_SEED = 2012


def paper_highway(seed: int = _SEED) -> Any:
    """The rebuilt 2000 m highway of the paper's Figure 13: ISO 8608 class A (0.05 m
    spacing) with a 0.85 m undulation of 0.5 mm amplitude over its whole length (the
    short-wave content the paper sees in Figure 17). Returns a :class:`~roadvib.profile.base.Profile`."""
    from roadvib.profile.generate import add_undulation, iso8608_profile

    base = iso8608_profile(2000.0, 0.05, iso_class="A", seed=seed,
                           name="highway (Barbosa 2012, rebuilt)")
    return add_undulation(base, amplitude=0.5e-3, wavelength=0.85, start=0.0, end=2000.0)


def _check(number: int) -> int:
    try:
        n = int(number)
    except (TypeError, ValueError):
        n = -1
    if n not in PAPER_FIGURES:
        raise ParameterError("figure", f"no paper figure {number!r}; choose from "
                             f"{', '.join(str(k) for k in PAPER_FIGURES)}")
    return n


def paper_figure_data(number: int, *, seed: int = _SEED) -> dict[str, Any]:
    """The data of one paper figure, computed by the library.

    Parameters
    ----------
    number
        Figure number (5, 7, 13, 15, 17, 19 or 23).
    seed
        Seed of the rebuilt roads.

    Returns
    -------
    dict
        Arrays in SI units: ``frequency_hz`` and ``heave_inertance``/``pitch_inertance``
        (|ω²H|, (m/s²)/m and (rad/s²)/m), ``bounce_filter``/``pitch_filter`` (-) for 5 and
        7; ``distance_m``, ``elevation_m`` (and ``detail_m``, ``detail_band_m``) for 13
        and 15; ``n_cycles_per_m``, ``gd_m3``, ``iso_class`` for 17 and 19;
        ``frequency_hz``, ``heave_acceleration_psd``, ``pitch_acceleration_psd`` for 23.
        Always ``caption``.
    """
    from roadvib.profile.generate import paper_undulating_road
    from roadvib.vehicle import load_vehicle

    n = _check(number)
    out: dict[str, Any] = {"number": n, "caption": PAPER_FIGURES[n]}
    if n in _SPEEDS:
        car = load_vehicle("barbosa2012")
        v = _SPEEDS[n]
        f = np.geomspace(0.1, 30.0, 2000)
        frf = car.frf(f, v, ["heave", "pitch"], kind="inertance")
        wb = float(np.ptp(car.input_offsets_m()))
        out.update(speed_m_s=v, wheelbase_m=wb, frequency_hz=f,
                   heave_inertance=frf.magnitude("heave")[0], pitch_inertance=frf.magnitude("pitch")[0],
                   bounce_filter=np.abs(np.cos(np.pi * f * wb / v)),
                   pitch_filter=np.abs(np.sin(np.pi * f * wb / v)))
        return out
    road = paper_highway(seed) if n in (13, 17) else paper_undulating_road(seed=seed)
    if n in (13, 15):
        from roadvib.plot.profile import band_passed

        x = road.distance
        z = road.elevation[0]
        out.update(distance_m=x, elevation_m=z - np.polyval(np.polyfit(x, z, 1), x))
        if n == 15:
            out.update(detail_band_m=(20.0, 60.0), detail_m=band_passed(road, (20.0, 60.0))[0])
        return out
    if n in (17, 19):
        from roadvib.road import spectrum

        sp = spectrum.psd(road, longest_wavelength=100.0, shortest_wavelength=0.5)
        ok = sp.valid & (sp.n > 0)
        fit = spectrum.fit_iso8608(sp)
        out.update(n_cycles_per_m=sp.n[ok], gd_m3=sp.gd[0][ok], iso_class=fit.iso_class,
                   gd_n0_m3=fit.gd_n0_m3, peaks=spectrum.signature(road, shortest_wavelength=0.5))
        return out
    from roadvib.response.spectral import response

    r = response(load_vehicle("barbosa2012"), road, 120 / 3.6, outputs=["heave_acceleration", "pitch_acceleration"])
    f = r.frequency_hz
    sel = (f >= 0.5) & (f <= 20.0) & (r.weights[0] > 0)
    assert r.psd is not None
    out.update(speed_m_s=120 / 3.6, frequency_hz=f[sel], heave_acceleration_psd=r.psd[0, 0, sel],
               pitch_acceleration_psd=r.psd[1, 0, sel], rms=r.rms[:, 0])
    return out


def paper_figure(number: int, *, seed: int = _SEED) -> Any:
    """Draw one of the paper's figures (see the module table).

    Parameters
    ----------
    number
        Figure number (5, 7, 13, 15, 17, 19 or 23).
    seed
        Seed of the rebuilt roads.

    Returns
    -------
    matplotlib.figure.Figure
        With constrained layout; ``fig.roadvib_data`` holds :func:`paper_figure_data`.
    """
    import matplotlib.pyplot as plt

    from roadvib.plot.response import quantity_label
    from roadvib.standards import iso_8608

    d = paper_figure_data(number, seed=seed)
    n = d["number"]
    if n in _SPEEDS:
        fig, axs = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
        f = d["frequency_hz"]
        for ax, key, filt, unit in ((axs[0], "heave", "bounce_filter", "(m/s²)/m"),
                                    (axs[1], "pitch", "pitch_filter", "(rad/s²)/m")):
            ax.loglog(f, d[f"{key}_inertance"], label=f"{key} inertance")
            ax.set_xlabel("Frequency (Hz)")
            ax.set_ylabel(f"{key.capitalize()} inertance |ω²H| ({unit})")
            ax.grid(True, which="both", alpha=0.3)
            tw = ax.twinx()
            tw.semilogx(f, d[filt], color="0.55", lw=0.8, marker="s", ms=2, markevery=40,
                        label=f"{filt.split('_')[0]} wheelbase filter")
            tw.set_ylabel("Wheelbase filter (-)")
            tw.set_ylim(0, 1.05)
            h1, l1 = ax.get_legend_handles_labels()
            h2, l2 = tw.get_legend_handles_labels()
            ax.legend(h1 + h2, l1 + l2, fontsize="small", loc="upper center", ncol=2,
                      bbox_to_anchor=(0.5, -0.16), frameon=False)
    elif n in (13, 15):
        rows = 2 if n == 15 else 1
        fig, axs = plt.subplots(rows, 1, figsize=(10, 2.8 * rows + 0.6), squeeze=False,
                                layout="constrained", sharex=True)
        ax = axs[0, 0]
        ax.plot(d["distance_m"], d["elevation_m"] * 1e3, lw=0.6)
        ax.set_ylabel("Elevation − grade line (mm)")
        ax.grid(True, alpha=0.3)
        if n == 15:
            lo, hi = d["detail_band_m"]
            axs[1, 0].plot(d["distance_m"], d["detail_m"] * 1e3, lw=0.8)
            axs[1, 0].axvspan(100, 300, color="tab:orange", alpha=0.12, label="undulation (100–300 m)")
            axs[1, 0].set_ylabel(f"Waves {lo:g}–{hi:g} m (mm)")
            axs[1, 0].legend(fontsize="small", loc="lower left")
            axs[1, 0].grid(True, alpha=0.3)
        axs[-1, 0].set_xlabel("Chainage (m)")
    elif n in (17, 19):
        fig, ax = plt.subplots(figsize=(8, 4.2), layout="constrained")
        nn = d["n_cycles_per_m"]
        ax.loglog(nn, d["gd_m3"], lw=0.8, label=f"measured PSD (ISO 8608 class {d['iso_class']})")
        for cls in iso_8608.CLASSES[:3]:
            ax.loglog(nn, iso_8608.gd(nn, iso_8608.gd_n0_of_class(cls)), color="0.6", lw=0.7, ls="--")
            ax.annotate(cls, (nn[-1], float(iso_8608.gd(nn[-1], iso_8608.gd_n0_of_class(cls)))),
                        fontsize="small", color="0.4", xytext=(3, 0), textcoords="offset points")
        for p in d["peaks"][:3]:
            ax.axvline(p.n_cycles_per_m, color="tab:red", lw=0.8, ls=":")
            ax.annotate(f"{p.wavelength_m:.2f} m", (p.n_cycles_per_m, float(np.max(d["gd_m3"]))),
                        fontsize="small", color="tab:red", rotation=90, va="top", ha="right")
        ax.set_xlabel("Spatial frequency n (cycles/m)")
        ax.set_ylabel("Elevation PSD Gd(n) (m³)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small", loc="lower left")
    else:
        fig, axs = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
        for ax, key, unit in ((axs[0], "heave_acceleration", "m/s²"), (axs[1], "pitch_acceleration", "rad/s²")):
            ax.loglog(d["frequency_hz"], d[f"{key}_psd"])
            ax.set_xlabel("Frequency (Hz)")
            ax.set_ylabel(quantity_label(key, unit, psd=True))
            ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"Figure {n}: {d['caption']}", fontsize="medium")
    fig.roadvib_data = d  # type: ignore[attr-defined]
    return fig
