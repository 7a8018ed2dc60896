"""Spectral (random-vibration) response of a vehicle to a road: PSD and band-limited RMS.

The road is described by its one-sided displacement PSD in spatial frequency,
``Gd(n)`` (m³, ``n`` in cycles/m). At speed ``V`` the road seen by the first wheel has the
one-sided temporal PSD

    S(f; V) = Gd(f / V) / V          (m²/Hz, f = V n),

and an output of the vehicle with FRF ``H(f, V)`` (wheelbase delays included) has the
response PSD ``G(f) = |H(f, V)|² S(f; V)`` and the band-limited mean square

    σ² = ∫_{V n1}^{V n2} |H(f, V)|² S(f; V) df  =  ∫_{n1}^{n2} |H(V n, V)|² Gd(n) dn,

over the spatial band ``[n1, n2]`` (default 0.01–10 cycles/m, i.e. wavelengths 0.1–100 m).
(Barbosa 2012, §4–5, eqs. 18–20, with the Jacobian ``1/V`` eq. 18 misses; see docs/method.md §3.)

Numerics: the integral is evaluated on a log-spaced frequency grid (default 1000 points per
decade, about 0.23 % steps, far below the half-power width ``2ζ f`` of any mode with
``ζ ≥ 0.01`` and 10+ points per period of the wheelbase filter up to 10 cycles/m for
wheelbases below 25 m) with the trapezoidal rule clipped exactly at each speed's band
edges (the quadrature is exact for integrands linear between grid points). Both the PSD
and the RMS come from the one power kernel, :mod:`roadvib.response.power` (a speed sweep
uses one grid covering every speed's band, so it costs one receptance evaluation and a few
matrix products).

The road input (the PSD sources and, for two-track vehicles, the left/right cross-spectral
model ``σ² = Σ_f w Σ_jk Y_j S_{t_j t_k}(f/V)/V e^{−iω(x_j−x_k)/V} Y_k*``) is described in
:mod:`roadvib.road.input_spectrum` and built for a vehicle by
:func:`roadvib.response.inputs.track_inputs`. One-track vehicles (quarter and half car,
trucks) use a single PSD.

References
----------
.. [1] Barbosa, R. S. (2012). Vehicle dynamic response due to pavement roughness.
       J. Braz. Soc. Mech. Sci. & Eng., §4–5.
.. [2] ISO 8608:2016, Mechanical vibration — Road surface profiles — Reporting of measured data.
.. [3] Newland, D. E. (1993). An Introduction to Random Vibrations, Spectral and Wavelet
       Analysis, 3rd ed., ch. 7 (response PSD of linear systems).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from roadvib.errors import AnalysisError, ParameterError
from roadvib.limits import check_allocation
from roadvib.profile import Profile
from roadvib.response.inputs import track_inputs
from roadvib.response.power import band_rms, clipped_trapezoid_weights, output_spectra
from roadvib.results import concise_repr
from roadvib.road.input_spectrum import (
    DEFAULT_BAND,
    CoherenceModel,
    RoadSpectrum,
    TrackInputs,
    check_band,
    spectrum_of,
)
from roadvib.vehicle.base import VehicleModel, require_vehicle
from roadvib.vehicle.frf import FRF

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "DEFAULT_POINTS_PER_DECADE",
    "TYRE_LIFT_OFF_RMS",
    "ModelValidityWarning",
    "Response",
    "default_outputs",
    "octave_band_edges",
    "response",
    "warn_if_wheel_lifts_off",
]

DEFAULT_POINTS_PER_DECADE = 1000
"""Default density of the log-spaced frequency grid."""


# ---------------------------------------------------------------------------- helpers
def default_outputs(model: VehicleModel) -> tuple[str, ...]:
    """Outputs reported by default: body heave and pitch acceleration (the paper's), roll and
    seat acceleration where the model has them, then every displacement-level output (heave, pitch, wheels, body points above the axles,
    suspension travel) and the tyre load ratios; tyre forces in N are left out."""
    names = model.output_names()
    first = [o for o in ("heave_acceleration", "pitch_acceleration", "roll_acceleration", "seat_acceleration")
             if o in names]
    rest = [o for o in model.output_specs() if not o.endswith("_force")]
    return tuple(first + rest)


def octave_band_edges(f_lo: float, f_hi: float, *, fraction: int = 1, base: float = 1.0) -> np.ndarray:
    """Edges of 1/``fraction``-octave bands (base 2) centred on ``base · 2^(k/fraction)``
    covering ``[f_lo, f_hi]``; the unit is that of the arguments (Hz or m)."""
    k0 = int(np.floor(np.log2(f_lo / base) * fraction - 0.5))
    k1 = int(np.ceil(np.log2(f_hi / base) * fraction + 0.5))
    return base * 2.0 ** ((np.arange(k0, k1 + 1) + 0.5) / fraction)


# ---------------------------------------------------------------------------- result
@dataclass(frozen=True, eq=False)
class Response:
    """Spectral response of a vehicle to a road at one or more speeds.

    Attributes
    ----------
    frequency_hz
        Frequency grid, Hz, ``(f,)`` (log-spaced; covers every speed's band).
    speeds_m_s
        Speeds, m/s, ``(V,)``.
    outputs
        Output names.
    psd
        One-sided response PSD ``|H|² S``, ``(o, V, f)``, in ``unit²/Hz`` (None when not kept).
        Values outside a speed's band are computed but not counted in :attr:`rms`.
    rms
        Band-limited RMS, ``(o, V)``, in :attr:`units`.
    units
        SI unit of each output's signal (m/s², rad/s², m, 1 …).
    band_cycles_per_m
        Spatial band ``(n1, n2)`` integrated, cycles/m.
    weights
        Quadrature weights ``(V, f)``, Hz: ``mean square = Σ_f psd · weights`` (zero outside
        each speed's band ``[V n1, V n2]``).
    road
        The road PSD used (track 0's for a measured two-track road).
    vehicle
        Vehicle name.
    inputs
        Left/right input model of a two-track vehicle (None for one-track vehicles).
    note
        What was assumed about the road, when it needs saying (e.g. a one-track profile
        under a two-track vehicle, or a band clipped to what a profile supports: below two
        cycles per record, above its Nyquist ``1/(2 dx)`` cycles/m).
    """

    frequency_hz: np.ndarray
    speeds_m_s: np.ndarray
    outputs: tuple[str, ...]
    psd: np.ndarray | None
    rms: np.ndarray
    units: tuple[str, ...]
    band_cycles_per_m: tuple[float, float]
    weights: np.ndarray = field(repr=False)
    road: RoadSpectrum = field(repr=False)
    vehicle: str = ""
    inputs: TrackInputs | None = field(default=None, repr=False)
    note: str = ""

    def __post_init__(self) -> None:
        for name in ("frequency_hz", "speeds_m_s", "psd", "rms", "weights"):
            a = getattr(self, name)
            if a is None:
                continue
            a = np.array(a, dtype=float, copy=True)
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    # ---------------------------------------------------------------- access
    def index(self, output: str) -> int:
        """Position of an output."""
        try:
            return self.outputs.index(output)
        except ValueError:
            raise ParameterError("output", f"no output {output!r} in {', '.join(self.outputs)}") from None

    @property
    def mean_square(self) -> np.ndarray:
        """Band-limited mean square, ``(o, V)``, in ``unit²``."""
        return self.rms**2

    def rms_of(self, output: str, speed_index: int = 0) -> float:
        """RMS of one output at one speed."""
        return float(self.rms[self.index(output), speed_index])

    def unit(self, output: str) -> str:
        """Unit of an output's signal."""
        return self.units[self.index(output)]

    def psd_unit(self, output: str) -> str:
        """Unit of an output's PSD (``(unit)²/Hz``)."""
        return f"({self.unit(output)})^2/Hz"

    def road_psd(self, speed_index: int = 0) -> np.ndarray:
        """Road input PSD on :attr:`frequency_hz` at one speed, m²/Hz: ``S(f) = Gd(f/V)/V``
        ``(f,)`` for a one-track vehicle, the complex track cross-spectral matrix
        ``(2, 2, f)`` for a two-track one (what :func:`roadvib.response.comfort.spectral_comfort` takes)."""
        v = float(self.speeds_m_s[speed_index])
        if self.inputs is None:
            return self.road.temporal_psd(self.frequency_hz, v)
        return self.inputs.cross_psd(self.frequency_hz, v)

    def _need_psd(self) -> np.ndarray:
        if self.psd is None:
            raise AnalysisError("this Response was computed with keep_psd=False")
        return self.psd

    def band_mean_square(self, edges_hz: Sequence[float] | np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Contribution of frequency bands to each output's mean square.

        Parameters
        ----------
        edges_hz
            Band edges, Hz, increasing (default: octave bands centred on ``2^k`` Hz).

        Returns
        -------
        edges, contributions
            The edges ``(b+1,)`` and the mean square in each band ``(o, V, b)`` (unit²);
            the bands sum to :attr:`mean_square` when they cover the band. Each grid node's
            quadrature weight is assigned to the band that contains the node.
        """
        psd = self._need_psd()
        f = self.frequency_hz
        edges = octave_band_edges(f[0], f[-1]) if edges_hz is None else np.asarray(edges_hz, float)
        if edges.ndim != 1 or edges.size < 2 or np.any(np.diff(edges) <= 0):
            raise ParameterError("edges_hz", "need at least 2 increasing band edges")
        idx = np.searchsorted(edges, f, side="right") - 1
        contrib = np.zeros((*psd.shape[:2], edges.size - 1))
        ok = (idx >= 0) & (idx < edges.size - 1)
        for b in np.unique(idx[ok]):
            sel = idx == b
            contrib[:, :, b] = np.sum(psd[:, :, sel] * self.weights[None, :, sel], axis=-1)
        return edges, contrib

    # ---------------------------------------------------------------- export
    def to_dict(self, speed_index: int | None = 0, *, include_psd: bool = True) -> dict[str, Any]:
        """JSON-ready dictionary.

        With ``speed_index`` (default 0): ``speed_m_s``, ``band_cycles_per_m``, ``rms``
        {output: value}, ``units``, ``psd`` {``frequency_hz``, output: values} (the
        ``roadvib response --format json`` layout). With ``None``: the sweep, ``speeds_m_s``
        and ``rms`` {output: [value per speed]}.

        The two layouts are the JSON of ``roadvib response --speed`` (one speed, with its
        PSD) and ``roadvib response --speeds`` (a sweep, no PSD), and ``roadvib analyze``
        embeds the first; they stay as they are so that JSON does not change. The fields
        they share (``vehicle``, ``road``, ``band_cycles_per_m``, ``units``, ``inputs``,
        ``coherence``, ``note``) are the same; only ``speed_m_s``/``rms`` scalars become
        ``speeds_m_s``/``rms`` lists. :meth:`to_frame` is the one long table of every speed.
        """
        base: dict[str, Any] = {
            "vehicle": self.vehicle,
            "road": self.road.label,
            "band_cycles_per_m": list(self.band_cycles_per_m),
            "units": dict(zip(self.outputs, self.units, strict=True)),
        }
        if self.inputs is not None:
            base["inputs"] = self.inputs.to_dict()
            base["coherence"] = self.inputs.coherence
        if self.note:
            base["note"] = self.note
        if speed_index is None:
            base["speeds_m_s"] = self.speeds_m_s.tolist()
            base["rms"] = {o: self.rms[i].tolist() for i, o in enumerate(self.outputs)}
            return base
        k = int(speed_index)
        base["speed_m_s"] = float(self.speeds_m_s[k])
        base["rms"] = {o: float(self.rms[i, k]) for i, o in enumerate(self.outputs)}
        if include_psd and self.psd is not None:
            sel = self.weights[k] > 0
            psd: dict[str, Any] = {"frequency_hz": self.frequency_hz[sel].tolist()}
            for i, o in enumerate(self.outputs):
                psd[o] = self.psd[i, k, sel].tolist()
            base["psd"] = psd
            base["psd_units"] = {o: self.psd_unit(o) for o in self.outputs}
        return base

    def to_frame(self) -> Any:
        """Long-format :class:`pandas.DataFrame` of the RMS: ``speed_m_s, output, rms, unit``."""
        import pandas as pd

        rows = [
            {"speed_m_s": float(v), "output": o, "rms": float(self.rms[i, k]), "unit": self.units[i]}
            for k, v in enumerate(self.speeds_m_s)
            for i, o in enumerate(self.outputs)
        ]
        return pd.DataFrame(rows)

    __repr__ = concise_repr


# ---------------------------------------------------------------------------- compute
def response(
    vehicle: VehicleModel,
    road: RoadSpectrum | Profile,
    speeds_m_s: float | Sequence[float] | np.ndarray,
    *,
    outputs: Sequence[str] | None = None,
    band: tuple[float, float] = DEFAULT_BAND,
    points_per_decade: int = DEFAULT_POINTS_PER_DECADE,
    keep_psd: bool = True,
    track: int = 0,
    coherence: CoherenceModel | None = None,
    track_width_m: float | None = None,
) -> Response:
    """Response PSD and band-limited RMS of a vehicle on a road at one or more speeds.

    Parameters
    ----------
    vehicle
        The vehicle (:func:`roadvib.vehicle.load_vehicle` gives one from a name or a file).
    road
        Road PSD (:class:`RoadSpectrum`: ``RoadSpectrum.iso_class("C")``, ``.power_law``,
        ``.tabulated``, ``.from_psd``) or a :class:`~roadvib.profile.base.Profile` (its PSD by
        :meth:`RoadSpectrum.from_profile`; measured cross-spectra for two wheel paths).
    speeds_m_s
        Speed or speeds, m/s (> 0).
    outputs
        Output names (default :func:`default_outputs`).
    band
        Spatial band ``(n1, n2)``, cycles/m; at speed ``V`` the frequencies ``[V n1, V n2]``
        are integrated. A tabulated PSD further limits it to its own support.
    points_per_decade
        Density of the log-spaced frequency grid (>= 50).
    keep_psd
        Keep the response PSD ``(o, V, f)`` (needed for band contributions and plots).
    track
        Track of a multi-track profile to use (one-track vehicles; for a two-track vehicle
        the PSD fed to a model coherence).
    coherence
        Left/right input model of a two-track vehicle (ignored for one-track vehicles):
        ``None`` automatic (``"isotropic"`` for model roads, ``"measured"`` for a profile with
        >= 2 tracks, ``"identical"`` for a one-track profile, with a note), or
        ``"isotropic"``, ``"identical"``, ``"independent"``, ``"measured"``.
    track_width_m
        Wheel-path distance for the isotropic model, m (default the vehicle's mean track).

    Returns
    -------
    Response

    Warns
    -----
    ModelValidityWarning
        When the RMS of a dynamic tyre load ratio exceeds 1/3 at a speed (the wheel lifts
        off: outside the linear model).

    Notes
    -----
    ``σ² = Σ_f w(V, f) S(f; V) |Σ_j Y_j(f) e^{−2πi f x_j/V}|²`` with ``S = Gd(f/V)/V`` and the
    clipped trapezoid weights ``w``; two tracks: ``Σ_f w Σ_jk Re(Y_j Y_k* S_{t_j t_k}
    e^{−iω(x_j−x_k)/V})``; see the module docstring.

    Examples
    --------
    >>> from roadvib.road.input_spectrum import RoadSpectrum
    >>> from roadvib.vehicle import load_vehicle
    >>> r = response(load_vehicle("barbosa2012"), RoadSpectrum.iso_class("C"), 120 / 3.6)
    >>> round(r.rms_of("heave_acceleration"), 3) > 0
    True
    """
    model = require_vehicle(vehicle)
    v = np.atleast_1d(np.asarray(speeds_m_s, dtype=float))
    if v.ndim != 1 or np.any(~np.isfinite(v)) or np.any(v <= 0):
        raise ParameterError("speed", "speeds must be finite and > 0 m/s")
    n1, n2 = check_band(band)
    if int(points_per_decade) < 50:
        raise ParameterError("points_per_decade", f"must be >= 50, got {points_per_decade!r}")
    groups = np.asarray(model.input_tracks(), dtype=int)
    inputs = None
    if np.any(groups != groups[0]):
        inputs = track_inputs(road, model, coherence=coherence, track_width_m=track_width_m,
                              track=track, band=(n1, n2))
        spec = inputs.spectra[0]
        lo_s, hi_s = inputs.support
    else:
        spec = spectrum_of(road, track=track)
        lo_s, hi_s = spec.support
    n1e, n2e = max(n1, lo_s), min(n2, hi_s)
    if not n1e < n2e:
        raise AnalysisError(
            f"band {n1:g}-{n2:g} cycles/m lies outside the road PSD's range {lo_s:g}-{hi_s:g} cycles/m"
        )
    outs = tuple(outputs) if outputs is not None else default_outputs(model)
    units = tuple(model.output_unit(o) for o in outs)

    f_lo, f_hi = float(v.min()) * n1e, float(v.max()) * n2e
    npts = int(np.ceil(np.log10(f_hi / f_lo) * int(points_per_decade))) + 1
    n_in = len(model.input_names)
    check_allocation(float(v.size) * max(npts, 3),
                     16.0 * (len(outs) * (2 + n_in) + 2 * n_in + 4 + (8 if inputs is not None else 0)),
                     parameter="speeds_m_s (CLI --speeds)", what="speed x frequency points",
                     hint="fewer speeds or a narrower speed range")
    f = np.geomspace(f_lo, f_hi, max(npts, 3))
    wq = clipped_trapezoid_weights(f, v * n1e, v * n2e)  # (V, f)
    frf = FRF.from_model(model, f, v, outs)
    # one PSD for a one-track vehicle, (V, f); the track cross-spectral matrix, (2, 2, V, f)
    road_in = spec.temporal_psd(f[None, :], v[:, None]) if inputs is None else inputs.cross_psd(f, v)
    rms = band_rms(frf, road_in, (v * n1e, v * n2e))
    psd = output_spectra(frf, road_in) if keep_psd else None
    warn_if_wheel_lifts_off(outs, rms, speeds_m_s=v)
    return Response(
        frequency_hz=f,
        speeds_m_s=v,
        outputs=outs,
        psd=psd,
        rms=rms,
        units=units,
        band_cycles_per_m=(n1e, n2e),
        weights=wq,
        road=spec,
        vehicle=model.name,
        inputs=inputs,
        note="; ".join(t for t in (inputs.note if inputs is not None else "",
                                   _band_note(road, (n1, n2), hi_s)) if t),
    )


#: RMS dynamic tyre load ratio above which the linear model is out of its range: 3 sigma
#: then exceeds the static load, so the wheel lifts off (a Gaussian response), which a
#: linear tyre (pulling the road as well as pushing it) cannot represent.
TYRE_LIFT_OFF_RMS = 1.0 / 3.0


class ModelValidityWarning(RuntimeWarning):
    """A result outside the validity of the linear vehicle model (e.g. a wheel that lifts
    off: :data:`TYRE_LIFT_OFF_RMS`); the CLI prints it as one ``roadvib: warning:`` line."""


def warn_if_wheel_lifts_off(outputs: Sequence[str], rms: ArrayLike, *,
                            speeds_m_s: ArrayLike | None = None, stacklevel: int = 3) -> None:
    """Warn (:class:`ModelValidityWarning`, one message) when the RMS of a dynamic tyre
    load ratio (``*tyre_load_ratio`` outputs, dimensionless) exceeds
    :data:`TYRE_LIFT_OFF_RMS`.

    Parameters
    ----------
    outputs
        Output names.
    rms
        RMS per output (a number, or one per speed), in the outputs' units.
    speeds_m_s
        Speeds of the RMS columns, m/s (named in the message).
    stacklevel
        As :func:`warnings.warn`.
    """
    over = []
    table = np.asarray(rms, dtype=float)
    for i, o in enumerate(outputs):
        if not o.endswith("tyre_load_ratio"):
            continue
        vals = np.atleast_1d(table[i])
        k = int(np.nanargmax(vals)) if np.isfinite(vals).any() else -1
        if k >= 0 and vals[k] > TYRE_LIFT_OFF_RMS:
            at = ("" if speeds_m_s is None or vals.size < 2
                  else f" at {float(np.atleast_1d(speeds_m_s)[k]) * 3.6:.4g} km/h")
            over.append(f"{o} RMS {vals[k]:.3g}{at}")
    if over:
        warnings.warn(
            f"{', '.join(over)} above 1/3: the wheel lifts off the road (3 sigma above the "
            "static load), which the linear tyre model cannot represent; the results "
            "(accelerations, a_w, loads) are outside the model's validity",
            ModelValidityWarning, stacklevel=stacklevel)


def _band_note(road: RoadSpectrum | Profile, band: tuple[float, float], highest: float) -> str:
    """A measured profile's note on the band edges it does not support ('' otherwise): the
    lowest frequency (two cycles per record) and the highest, ``highest`` (cycles/m, the
    Nyquist ``1/(2 dx)`` of the PSD estimate), to which the upper edge is clipped."""
    from roadvib.road.input_spectrum import record_band_note

    if not isinstance(road, Profile):
        return ""
    notes = [record_band_note(road, band)]
    nyquist = 0.5 / road.dx
    if band[1] > nyquist * (1 + 1e-9):
        notes.append(f"profile sampled every {road.dx:g} m: band ends at {highest:.4g} cycles/m "
                     f"(Nyquist 1/(2 dx) = {nyquist:.4g}) instead of {band[1]:g} cycles/m")
    return "; ".join(t for t in notes if t)
