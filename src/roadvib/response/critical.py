"""Critical speeds, harmful wavelengths and the road wavelength bands that drive a response.

- Harmful wavelength of a mode at speed ``V``: the road wavelength that excites the mode's
  frequency, ``λ = V / f`` (Barbosa 2012 §5; ``V/f``, not ``V/ω``, see ``docs/method.md`` §2).
- Critical speeds: a two-axle vehicle filters the road by its wheelbase ``L``; the pure
  geometric filters are ``|cos(π f L/V)|`` (bounce, in-phase axles) and ``|sin(π f L/V)|``
  (pitch, anti-phase). Their maxima lie at ``f L / V = k`` (bounce, k = 1, 2 …) and
  ``f L / V = k + 1/2`` (pitch, k = 0, 1 …). A mode is excited hardest when such a maximum
  meets its frequency: ``V = L f_mode / k`` (bounce) and ``V = L f_mode / (k + 1/2)``
  (pitch), the dimensionally consistent form of the paper's eq. (21).
- Wavelength bands: at one speed every response frequency ``f`` comes from the road
  wavelength ``V/f``, so the response mean square splits over road wavelength bands; the
  ranking says which part of the road's own PSD drives each output (the paper: at 120 km/h
  the ~34 m content of the undulating road excites the first body mode).

References
----------
.. [1] Barbosa, R. S. (2012), §5, eq. (21) (corrected in ``docs/method.md`` §2).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from roadvib.errors import ParameterError
from roadvib.response.spectral import Response, octave_band_edges
from roadvib.results import concise_repr, records_frame
from roadvib.vehicle.base import VehicleModel, require_vehicle
from roadvib.vocab import WheelbaseFilter

__all__ = [
    "BandContributions",
    "CriticalSpeed",
    "HarmfulWavelength",
    "WavelengthBand",
    "critical_speeds",
    "dominant_wavelength",
    "harmful_wavelengths",
    "wavelength_contributions",
    "wheelbase_m",
]


def wheelbase_m(model: VehicleModel) -> float | None:
    """Distance between the first and last road input on the first track, m (None for a
    single input)."""
    x = np.asarray(model.input_offsets_m(), dtype=float)
    tracks = np.asarray(model.input_tracks())
    x = x[tracks == tracks[0]]
    if x.size < 2:
        return None
    return float(x.max() - x.min())


@dataclass(frozen=True)
class HarmfulWavelength:
    """The road wavelength that excites one mode at one speed, ``λ = V / f``.

    Attributes
    ----------
    mode
        Mode label; ``index`` is its 1-based position in the model's modes.
    frequency_hz
        Undamped natural frequency ``|λ|/2π``, Hz (near which base-excited responses peak).
    damped_hz
        Damped natural frequency, Hz.
    damping_ratio
        Modal damping ratio, -.
    speed_m_s
        The speed, m/s.
    wavelength_m
        ``V / frequency_hz``, m.
    """

    mode: str
    index: int
    frequency_hz: float
    damped_hz: float
    damping_ratio: float
    speed_m_s: float
    wavelength_m: float

    @property
    def spatial_frequency_cycles_per_m(self) -> float:
        """``frequency_hz / V``, cycles/m."""
        return self.frequency_hz / self.speed_m_s

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary: ``mode``, ``index``, ``frequency_hz``, ``damped_hz``,
        ``damping_ratio``, ``wavelength_m``, ``spatial_frequency_cycles_per_m``."""
        return {
            "mode": self.mode,
            "index": self.index,
            "frequency_hz": self.frequency_hz,
            "damped_hz": self.damped_hz,
            "damping_ratio": self.damping_ratio,
            "wavelength_m": self.wavelength_m,
            "spatial_frequency_cycles_per_m": self.spatial_frequency_cycles_per_m,
        }

    __repr__ = concise_repr

    def to_frame(self) -> Any:
        """One-row :class:`pandas.DataFrame` of :meth:`to_dict`."""
        return records_frame([self.to_dict()])


def harmful_wavelengths(vehicle: VehicleModel, speed_m_s: float) -> list[HarmfulWavelength]:
    """Road wavelength that excites each mode at a speed, ``λ = V / f``.

    Parameters
    ----------
    vehicle
        The vehicle.
    speed_m_s
        Speed, m/s (> 0).

    Returns
    -------
    list of HarmfulWavelength
        One per mode with a positive frequency, in the model's mode order.
    """
    v = float(speed_m_s)
    if not np.isfinite(v) or v <= 0:
        raise ParameterError("speed", f"must be > 0 m/s, got {speed_m_s!r}")
    model = require_vehicle(vehicle)
    return [HarmfulWavelength(m.label, i + 1, m.undamped_hz, m.damped_hz, m.damping_ratio, v,
                              v / m.undamped_hz)
            for i, m in enumerate(model.modes()) if m.undamped_hz > 0]


@dataclass(frozen=True)
class CriticalSpeed:
    """A speed at which a wheelbase-filter maximum falls on a mode's frequency.

    Attributes
    ----------
    mode
        Mode label; ``mode_index`` is 1-based.
    frequency_hz
        Mode frequency (undamped), Hz.
    filter
        ``"bounce"`` (maxima of ``|cos(π f L/V)|``) or ``"pitch"`` (of ``|sin|``).
    order
        ``k`` in ``f L / V = k`` (bounce) or ``k + 1/2`` (pitch).
    speed_m_s
        The critical speed, m/s.
    wavelength_m
        The road wavelength at that speed, ``V / f`` (``L/k`` or ``L/(k + 1/2)``), m.
    """

    mode: str
    mode_index: int
    frequency_hz: float
    filter: WheelbaseFilter
    order: float
    speed_m_s: float
    wavelength_m: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary."""
        return {
            "mode": self.mode, "mode_index": self.mode_index, "frequency_hz": self.frequency_hz,
            "filter": self.filter, "order": self.order, "speed_m_s": self.speed_m_s,
            "speed_km_h": self.speed_m_s * 3.6, "wavelength_m": self.wavelength_m,
        }

    __repr__ = concise_repr

    def to_frame(self) -> Any:
        """One-row :class:`pandas.DataFrame` of :meth:`to_dict`."""
        return records_frame([self.to_dict()])


def critical_speeds(
    vehicle: VehicleModel,
    *,
    speed_range_m_s: tuple[float, float] = (1.0, 70.0),
    max_order: int = 10,
) -> list[CriticalSpeed]:
    """Speeds where a maximum of the wheelbase filter meets a mode.

    Parameters
    ----------
    vehicle
        The vehicle.
    speed_range_m_s
        Keep speeds inside this range, m/s.
    max_order
        Largest ``k`` considered.

    Returns
    -------
    list of CriticalSpeed
        Sorted by mode, then descending speed; empty for a single-input vehicle.

    Notes
    -----
    Bounce filter maxima ``f L/V = k`` (k ≥ 1) give ``V = L f/k``; pitch filter maxima
    ``f L/V = k + ½`` (k ≥ 0) give ``V = L f/(k + ½)``. Both filters are listed for every
    mode: which one matters depends on the output (heave sees the bounce filter, pitch the
    pitch filter) and on the mode shape.
    """
    model = require_vehicle(vehicle)
    L = wheelbase_m(model)
    if L is None or L <= 0:
        return []
    lo, hi = (float(s) for s in speed_range_m_s)
    if not 0 < lo < hi:
        raise ParameterError("speed_range", f"need 0 < low < high m/s, got {speed_range_m_s!r}")
    out: list[CriticalSpeed] = []
    for i, m in enumerate(model.modes()):
        f = m.undamped_hz
        cands: list[tuple[WheelbaseFilter, float]] = [("bounce", float(k)) for k in range(1, max_order + 1)]
        cands += [("pitch", k + 0.5) for k in range(max_order + 1)]
        for filt, order in cands:
            v = L * f / order
            if lo <= v <= hi:
                out.append(CriticalSpeed(m.label, i + 1, f, filt, order, v, L / order))
    out.sort(key=lambda c: (c.mode_index, -c.speed_m_s))
    return out


@dataclass(frozen=True)
class WavelengthBand:
    """One road wavelength band's contribution to an output's mean square
    (:meth:`BandContributions.ranked`).

    Attributes
    ----------
    wavelength_min_m, wavelength_max_m
        Band edges as road wavelengths, m.
    centre_m
        Geometric band centre, m.
    mean_square
        The output's mean square in the band, in the output's unit².
    fraction
        Share of the band in the output's band-limited mean square, -.
    """

    wavelength_min_m: float
    wavelength_max_m: float
    centre_m: float
    mean_square: float
    fraction: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary of the fields."""
        return {"wavelength_min_m": self.wavelength_min_m, "wavelength_max_m": self.wavelength_max_m,
                "centre_m": self.centre_m, "mean_square": self.mean_square, "fraction": self.fraction}

    __repr__ = concise_repr

    def to_frame(self) -> Any:
        """One-row :class:`pandas.DataFrame` of :meth:`to_dict`."""
        return records_frame([self.to_dict()])


@dataclass(frozen=True, eq=False)
class BandContributions:
    """Contribution of road wavelength bands to each output's mean square at one speed.

    Attributes
    ----------
    edges_m
        Band edges as road wavelengths, m, decreasing (``(b+1,)``).
    centres_m
        Geometric band centres, m.
    outputs
        Output names.
    mean_square
        Mean square per band, ``(o, b)``, in the output's unit².
    speed_m_s
        The speed, m/s.
    """

    edges_m: np.ndarray
    centres_m: np.ndarray
    outputs: tuple[str, ...]
    mean_square: np.ndarray = field(repr=False)
    speed_m_s: float

    @property
    def fraction(self) -> np.ndarray:
        """Share of each band in the output's band-limited mean square, ``(o, b)``."""
        tot = self.mean_square.sum(axis=-1, keepdims=True)
        return np.divide(self.mean_square, tot, out=np.zeros_like(self.mean_square), where=tot > 0)

    def ranked(self, output: str, top: int | None = None) -> list[WavelengthBand]:
        """Bands of one output with a nonzero share, largest contribution first (at most
        ``top``)."""
        i = self.outputs.index(output)
        order = np.argsort(-self.mean_square[i])
        frac = self.fraction
        rows = [
            WavelengthBand(
                wavelength_min_m=float(self.edges_m[b + 1]),
                wavelength_max_m=float(self.edges_m[b]),
                centre_m=float(self.centres_m[b]),
                mean_square=float(self.mean_square[i, b]),
                fraction=float(frac[i, b]),
            )
            for b in order
            if self.mean_square[i, b] > 0
        ]
        return rows[:top] if top else rows

    def dominant(self, output: str) -> float:
        """Centre wavelength (m) of the band contributing most to ``output``."""
        i = self.outputs.index(output)
        return float(self.centres_m[int(np.argmax(self.mean_square[i]))])

    __repr__ = concise_repr

    def _rows(self) -> list[dict[str, Any]]:
        frac = self.fraction
        return [{"output": o, "wavelength_max_m": float(self.edges_m[b]),
                 "wavelength_min_m": float(self.edges_m[b + 1]), "centre_m": float(self.centres_m[b]),
                 "mean_square": float(self.mean_square[i, b]), "fraction": float(frac[i, b])}
                for i, o in enumerate(self.outputs) for b in range(self.centres_m.size)]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary: one row per output and band (wavelengths in m, mean square
        in the output's unit²)."""
        return {"speed_m_s": self.speed_m_s, "outputs": list(self.outputs), "bands": self._rows()}

    def to_frame(self) -> Any:
        """:class:`pandas.DataFrame`, one row per output and band."""
        return records_frame(self._rows())


def wavelength_contributions(
    resp: Response,
    *,
    speed_index: int = 0,
    edges_m: Sequence[float] | np.ndarray | None = None,
    fraction: int = 3,
) -> BandContributions:
    """Split each output's mean square over bands of road wavelength at one speed.

    Parameters
    ----------
    resp
        A :class:`~roadvib.response.spectral.Response` computed with ``keep_psd=True``.
    speed_index
        Which speed of the response.
    edges_m
        Band edges as wavelengths, m (any order); default 1/``fraction``-octave bands
        centred on ``2^(k/fraction)`` m covering the response's band.
    fraction
        Bands per octave for the default edges (3: one-third octaves).

    Returns
    -------
    BandContributions
    """
    v = float(resp.speeds_m_s[speed_index])
    n1, n2 = resp.band_cycles_per_m
    if edges_m is None:
        e = octave_band_edges(1.0 / n2, 1.0 / n1, fraction=fraction)
    else:
        e = np.asarray(edges_m, dtype=float)
        if e.ndim != 1 or e.size < 2 or np.any(e <= 0):
            raise ParameterError("edges_m", "need at least 2 positive wavelength band edges")
    e = np.sort(e)[::-1]  # decreasing wavelength = increasing frequency
    edges_hz, ms = resp.band_mean_square(v / e)
    del edges_hz
    centres = np.sqrt(e[:-1] * e[1:])
    return BandContributions(e, centres, resp.outputs, ms[:, speed_index, :], v)


def dominant_wavelength(resp: Response, output: str, *, speed_index: int = 0) -> float:
    """Road wavelength (m) at which an output's response power per logarithmic frequency
    interval, ``f G(f)``, peaks (parabolic refinement on the log grid): ``λ = V / f_peak``."""
    psd = resp._need_psd()
    i = resp.index(output)
    v = float(resp.speeds_m_s[speed_index])
    f = resp.frequency_hz
    inband = resp.weights[speed_index] > 0
    p = np.where(inband, f * psd[i, speed_index], 0.0)
    k = int(np.argmax(p))
    lf = np.log(f)
    if 0 < k < f.size - 1 and p[k - 1] > 0 and p[k + 1] > 0:
        y0, y1, y2 = np.log(p[k - 1 : k + 2])
        den = y0 - 2 * y1 + y2
        if den < 0:
            d = 0.5 * (y0 - y2) / den
            return float(v / np.exp(lf[k] + d * (lf[k + 1] - lf[k])))
    return float(v / f[k])
