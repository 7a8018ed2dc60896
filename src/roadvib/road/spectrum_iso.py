"""ISO 8608 bands, fit and class of a road profile spectrum.

:func:`band_centres` and :func:`band_average` (ISO 8608 octave and third-octave bands),
:func:`fit_iso8608` → :class:`ISO8608Fit`, :func:`classify` (every track of a
:class:`~roadvib.road.spectrum.SpatialSpectrum`) and :func:`classify_segments` →
:class:`SegmentClasses` (class per segment of a profile). All are re-exported by
:mod:`roadvib.road.spectrum` (``spectrum.fit_iso8608``, ``spectrum.classify``, …), which
estimates the spectra; PSDs are one-sided, ``Gd(n)`` in m³ versus ``n`` in cycles/m.

ISO 8608 fit (:func:`fit_iso8608`, :func:`classify`): the law ``Gd(n0) (n/n0)^-w`` is
fitted to **band averages** (third octaves by default) of the Welch PSD, in the log
domain, comparing each band average with the band average of the law over the same bins
(no centre-frequency approximation). The log of an average of ``ν`` degrees of freedom is
biased by ``ψ(ν/2) − ln(ν/2)`` (−0.58 Np, −2.5 dB, for a raw periodogram bin); this bias
is removed and each band is weighted by the inverse variance of its log, ``1/ψ'(ν/2)``,
capped at ``ν = 20``: bands resolved that well weigh equally (the ISO 8608 fit on log-log
axes, not dominated by the many short-wavelength bins), bands of few bins weigh less. ``ν`` is estimated as ``2 × averages × bins / 1.5`` (Hann equivalent noise
bandwidth 1.5 bins; overlap credited at 0.9,
:attr:`~roadvib.road.spectrum.SpatialSpectrum.degrees_of_freedom`). The class uses ``w = 2``; the free fit also
estimates ``w``.

References
----------
.. [1] ISO 8608:2016, Mechanical vibration — Road surface profiles — Reporting of measured
       data (clause 5, Annex C octave and third-octave bands, road classes).
.. [2] Bendat, J. S., Piersol, A. G. (2010), Random Data, 4th ed., Wiley, §8.5 (bias and
       variance of the log of a chi-square spectral estimate).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from roadvib.errors import AnalysisError, ParameterError
from roadvib.profile import Profile
from roadvib.results import column_records, concise_repr, records_frame, table_frame
from roadvib.standards import iso_8608

if TYPE_CHECKING:
    from roadvib.road.spectrum import SpatialSpectrum

__all__ = [
    "ISO8608Fit",
    "SegmentClasses",
    "band_average",
    "band_centres",
    "classify",
    "classify_many",
    "classify_segments",
    "fit_iso8608",
]

_HANN_ENBW = 1.5
_NU_CAP = 20.0


# ---------------------------------------------------------------------- bands
def band_centres(n_lo: float, n_hi: float, *, fraction: int = 3) -> np.ndarray:
    """ISO 8608 band centres ``2^(1/2 + i/fraction)`` cycles/m whose bands lie in ``[n_lo, n_hi]``.

    Octaves (``fraction=1``) are centred on … 0.0884, 0.177, 0.354, 0.707, 1.41, 2.83
    cycles/m; third octaves (3) interleave them.
    """
    if fraction not in (1, 3):
        raise ParameterError("fraction", f"must be 1 (octave) or 3 (third octave), got {fraction!r}")
    half = 2.0 ** (0.5 / fraction)
    i_lo = int(np.ceil((np.log2(n_lo * half) - 0.5) * fraction - 1e-9))
    i_hi = int(np.floor((np.log2(n_hi / half) - 0.5) * fraction + 1e-9))
    return 2.0 ** (0.5 + np.arange(i_lo, i_hi + 1) / fraction)


def band_average(
    n: np.ndarray,
    gd: np.ndarray,
    *,
    fraction: int = 3,
    n_range: tuple[float, float] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Average a PSD over ISO 8608 octave or third-octave bands.

    Parameters
    ----------
    n
        Spatial frequencies, cycles/m (uniform grid).
    gd
        One-sided PSD, m³ (frequency on the last axis).
    fraction
        1 for octaves, 3 for third octaves.
    n_range
        Only bands entirely inside this range (cycles/m); default the positive grid.

    Returns
    -------
    centres : numpy.ndarray
        Band centres, cycles/m (bands without any bin are dropped).
    gd_band : numpy.ndarray
        Mean PSD of the bins in each band ``[c 2^(-1/2f), c 2^(1/2f))``, m³ (equal to the
        band power divided by the bins' bandwidth).
    bins : numpy.ndarray
        Number of bins per band.
    """
    n = np.asarray(n, dtype=float)
    g = np.asarray(gd, dtype=float)
    lo, hi = n_range if n_range is not None else (n[n > 0].min(), n.max())
    centres = band_centres(lo, hi, fraction=fraction)
    half = 2.0 ** (0.5 / fraction)
    keep, vals, bins = [], [], []
    for c in centres:
        m = (n >= c / half) & (n < c * half)
        if m.any():
            keep.append(c)
            vals.append(g[..., m].mean(axis=-1))
            bins.append(int(m.sum()))
    if not keep:
        return np.empty(0), np.empty((*g.shape[:-1], 0)), np.empty(0, dtype=int)
    return np.asarray(keep), np.stack(vals, axis=-1), np.asarray(bins)


# ---------------------------------------------------------------------- ISO 8608
@dataclass(frozen=True)
class ISO8608Fit:
    """ISO 8608 fit of one track.

    Attributes
    ----------
    iso_class
        Class ``"A"`` … ``"H"`` from :attr:`gd_n0_m3` (w = 2).
    gd_n0_m3
        Fitted ``Gd(n0)`` with ``w = 2``, m³, at ``n0 = 0.1`` cycles/m.
    gd_n0_free_m3, waviness
        ``Gd(n0)`` (m³) and ``w`` of the free two-parameter fit.
    n_range
        Band used for the fit, cycles/m.
    n_bands
        Number of bands fitted.
    """

    iso_class: str
    gd_n0_m3: float
    gd_n0_free_m3: float
    waviness: float
    n_range: tuple[float, float]
    n_bands: int

    def trend(self, n: np.ndarray, *, free: bool = True) -> np.ndarray:
        """Fitted law at ``n`` (cycles/m), m³ (free fit by default, else w = 2)."""
        if free:
            return iso_8608.gd(n, self.gd_n0_free_m3, waviness=self.waviness)
        return iso_8608.gd(n, self.gd_n0_m3)

    __repr__ = concise_repr

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (``Gd(n0)`` in m³, band in cycles/m)."""
        return {"iso_class": self.iso_class, "gd_n0_m3": self.gd_n0_m3, "gd_n0_free_m3": self.gd_n0_free_m3,
                "waviness": self.waviness, "n_min_cycles_per_m": float(self.n_range[0]),
                "n_max_cycles_per_m": float(self.n_range[1]), "n_bands": self.n_bands}

    def to_frame(self) -> Any:
        """One-row :class:`pandas.DataFrame` of :meth:`to_dict`."""
        return records_frame([self.to_dict()])


def _log_bias_and_weight(nu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    from scipy.special import digamma, polygamma

    half = 0.5 * np.maximum(nu, 1.0)
    # inverse variance of the log, capped at 20 degrees of freedom: well-resolved bands
    # weigh equally (ISO 8608 fits bands on log-log axes), sparse ones less
    return digamma(half) - np.log(half), 1.0 / polygamma(1, np.minimum(half, _NU_CAP / 2))


def _band_groups(n: np.ndarray, mask: np.ndarray, band: tuple[float, float], fraction: int) -> list[np.ndarray]:
    """The PSD bins (boolean masks over ``n``, cycles/m) of each ``1/fraction``-octave band of
    ``band`` that holds any bin where ``mask``; at least two bands, else AnalysisError."""
    centres = band_centres(*band, fraction=fraction)
    half = 2.0 ** (0.5 / fraction)
    groups = []
    for c in centres:
        m = mask & (n >= c / half) & (n < c * half) & (n > 0)
        if m.any():
            groups.append(m)
    if len(groups) < 2:
        raise AnalysisError(f"too few bands for an ISO 8608 fit in {band[0]:.3g} … {band[1]:.3g} cycles/m")
    return groups


def _fit_bands(
    n: np.ndarray, g: np.ndarray, mask: np.ndarray, n_range: tuple[float, float],
    fraction: int, dof_bin: float,
) -> tuple[float, float, float, int]:
    """Return (Gd(n0) at w=2, Gd(n0) free, w free, n_bands) from bins where ``mask``."""
    from scipy.optimize import minimize_scalar

    groups = _band_groups(n, mask, n_range, fraction)
    bins = np.array([m.sum() for m in groups], dtype=float)
    obs = np.array([g[m].mean() for m in groups])
    if np.any(obs <= 0):
        raise AnalysisError("the PSD is zero in a band; cannot fit ISO 8608 (flat profile?)")
    bias, wt = _log_bias_and_weight(dof_bin * bins / _HANN_ENBW)
    y = np.log(obs) - bias
    ln_n = [np.log(n[m] / iso_8608.N0) for m in groups]
    sizes = [ln.size for ln in ln_n]

    def model_log(w: float) -> np.ndarray:
        # the band means of exp(-w ln n) (sum / count: the same arithmetic as np.mean)
        return np.log([np.exp(-w * ln).sum() / k for ln, k in zip(ln_n, sizes, strict=True)])

    def best_g0(w: float, ml: np.ndarray | None = None) -> float:
        ml = model_log(w) if ml is None else ml
        return float(np.sum(wt * (y - ml)) / wt.sum())

    def cost(w: float) -> float:
        ml = model_log(w)  # once per evaluation
        r = y - ml - best_g0(w, ml)
        return float(np.sum(wt * r * r))

    w_free = float(minimize_scalar(cost, bounds=(0.0, 6.0), method="bounded",
                                   options={"xatol": 1e-6}).x)
    return (float(np.exp(best_g0(iso_8608.W_CLASSIFICATION))), float(np.exp(best_g0(w_free))),
            w_free, len(groups))


def fit_iso8608(
    spectrum: SpatialSpectrum,
    *,
    track: str | int = 0,
    n_range: tuple[float, float] | None = None,
    fraction: int = 3,
    exclude: np.ndarray | None = None,
) -> ISO8608Fit:
    """Fit the ISO 8608 law to one track's PSD (see the module docstring for the method).

    Parameters
    ----------
    spectrum
        Result of :func:`~roadvib.road.spectrum.psd`.
    track
        Track name or index.
    n_range
        Fit band, cycles/m; default the spectrum's valid band.
    fraction
        Bands to average over before the fit: 3 (third octaves, default) or 1 (octaves).
    exclude
        Optional mask of bins to leave out (e.g. peaks when fitting a trend).

    Returns
    -------
    ISO8608Fit
        Class, ``Gd(n0)`` with ``w = 2`` and the free fit ``(Gd(n0), w)``.
    """
    rng = spectrum.band if n_range is None else (float(n_range[0]), float(n_range[1]))
    g = spectrum.track(track)
    mask = (spectrum.n >= rng[0]) & (spectrum.n <= rng[1])
    if exclude is not None:
        mask &= ~np.asarray(exclude, dtype=bool)
    g2, gf, w, nb = _fit_bands(spectrum.n, g, mask, rng, fraction, spectrum.degrees_of_freedom)
    return ISO8608Fit(iso_8608.class_from_gd_n0(g2), g2, gf, w, rng, nb)


def classify(spectrum: SpatialSpectrum, **options: object) -> dict[str, ISO8608Fit]:
    """ISO 8608 fit and class of every track of a spectrum.

    ``options`` go to :func:`fit_iso8608` (``n_range``, ``fraction``). Returns
    ``{track_name: ISO8608Fit}`` in track order.
    """
    return {
        name: fit_iso8608(spectrum, track=i, **options)  # type: ignore[arg-type]
        for i, name in enumerate(spectrum.track_names)
    }


def classify_many(spectra: Sequence[SpatialSpectrum], *, fraction: int = 3
                  ) -> tuple[list[list[str]], list[np.ndarray]]:
    """ISO 8608 class and ``Gd(n0)`` with ``w = 2`` of every track of many spectra, batched.

    The same numbers as ``[classify(sp) for sp in spectra]`` (their ``iso_class`` and
    ``gd_n0_m3``, bit for bit; the same errors, first in order): the fit with ``w = 2`` is a
    weighted mean (closed form), so no optimiser runs; spectra on the same frequency grid,
    band and degrees of freedom share the band masks, weights and model, and the band
    means of all their tracks are taken at once. The free fit (``w``) is not computed;
    use :func:`fit_iso8608` for it.

    Parameters
    ----------
    spectra
        Results of :func:`~roadvib.road.spectrum.psd` (each on its own valid band).
    fraction
        3 (third octaves, default) or 1 (octaves).

    Returns
    -------
    classes : list of list of str
        ``classes[i][t]``: class letter of spectrum ``i``, track ``t``.
    gd_n0 : list of numpy.ndarray
        ``gd_n0[i][t]``: ``Gd(n0)`` (w = 2), m³, of spectrum ``i``, track ``t``.
    """
    rows: list[np.ndarray | None] = [None] * len(spectra)
    # spectra with the same grid (bit for bit), band, degrees of freedom and track count;
    # the cheap key narrows, np.array_equal decides (no hashing of every grid)
    groups: dict[tuple[Any, ...], list[list[int]]] = {}
    for i, sp in enumerate(spectra):
        key = (sp.n.size, float(sp.n[-1]), sp.band, sp.degrees_of_freedom, sp.gd.shape[0])
        same = groups.setdefault(key, [])
        for idx in same:
            if np.array_equal(spectra[idx[0]].n, sp.n):
                idx.append(i)
                break
        else:
            same.append([i])
    failure: tuple[int, Exception] | None = None
    for idx in (idx for same in groups.values() for idx in same):
        sp0 = spectra[idx[0]]
        try:
            plan = _w2_plan(sp0.n.tobytes(), sp0.band, fraction, sp0.degrees_of_freedom)
        except AnalysisError as exc:  # too few bands: every spectrum of the group fails
            failure = min(failure or (idx[0], exc), (idx[0], exc), key=lambda t: t[0])
            continue
        g = np.concatenate([spectra[i].gd for i in idx])  # (k * tracks, f)
        try:
            g0 = plan(g)
        except _ZeroBand as zb:
            first = idx[zb.row // sp0.gd.shape[0]]
            zero = AnalysisError("the PSD is zero in a band; cannot fit ISO 8608 (flat profile?)")
            failure = min(failure or (first, zero), (first, zero), key=lambda t: t[0])
            continue
        for j, i in enumerate(idx):
            rows[i] = g0[j * sp0.gd.shape[0]:(j + 1) * sp0.gd.shape[0]]
    if failure is not None:
        raise failure[1]
    gd_rows = [r for r in rows if r is not None]
    classes = [[iso_8608.class_from_gd_n0(float(v)) for v in r] for r in gd_rows]
    return classes, gd_rows


class _ZeroBand(Exception):
    def __init__(self, row: int) -> None:
        self.row = row


@lru_cache(maxsize=16)
def _w2_plan(n_bytes: bytes, band: tuple[float, float], fraction: int, dof_bin: float) -> Any:
    """The ``w = 2`` fit of :func:`_fit_bands` on one grid (``n`` as the bytes of a float
    array, cycles/m), as a function of the PSD rows ``(k, f)`` -> ``Gd(n0)`` ``(k,)``, with
    the same arithmetic (so the same bits). Cached: the segments of every file of a batch
    share one grid. An :class:`AnalysisError` (too few bands) is raised, not cached."""
    n = np.frombuffer(n_bytes, dtype=float)
    mask = (n >= band[0]) & (n <= band[1])
    groups = _band_groups(n, mask, band, fraction)
    bins = np.array([m.sum() for m in groups], dtype=float)
    bias, wt = _log_bias_and_weight(dof_bin * bins / _HANN_ENBW)
    w = iso_8608.W_CLASSIFICATION
    ml = np.log([np.exp(-w * ln).sum() / ln.size
                 for ln in (np.log(n[m] / iso_8608.N0) for m in groups)])
    wsum = wt.sum()

    def fit(g: np.ndarray) -> np.ndarray:
        # each row's band as a contiguous run (summed pairwise, as g[m].mean() of one row)
        obs = np.stack([np.ascontiguousarray(g[:, m]).mean(axis=1) for m in groups], axis=1)
        bad = np.flatnonzero(np.any(obs <= 0, axis=1))
        if bad.size:
            raise _ZeroBand(int(bad[0]))
        y = np.log(obs) - bias
        return np.exp(np.sum(wt * (y - ml), axis=1) / wsum)

    return fit


@dataclass(frozen=True, eq=False)
class SegmentClasses:
    """ISO 8608 class per segment and track (result of :func:`classify_segments`).

    Attributes
    ----------
    start_m, end_m
        Segment chainages, m.
    track_names
        Track names.
    fits
        ``fits[i][t]`` is the :class:`ISO8608Fit` of segment ``i``, track ``t``.
    notes
        Clippings reported by :func:`~roadvib.road.spectrum.psd` (for the first segment; all share them).
    """

    start_m: np.ndarray
    end_m: np.ndarray
    track_names: tuple[str, ...]
    fits: tuple[tuple[ISO8608Fit, ...], ...]
    notes: tuple[str, ...] = field(default=())

    def classes(self) -> np.ndarray:
        """Class letters, shape ``(n_tracks, n_segments)``."""
        return np.array([[f.iso_class for f in seg] for seg in self.fits], dtype=object).T

    def gd_n0_m3(self) -> np.ndarray:
        """Fitted ``Gd(n0)`` (w = 2), m³, shape ``(n_tracks, n_segments)``."""
        return np.array([[f.gd_n0_m3 for f in seg] for seg in self.fits]).T

    __repr__ = concise_repr

    def _columns(self) -> dict[str, Any]:
        cols: dict[str, Any] = {"start_m": self.start_m, "end_m": self.end_m}
        classes, gd = self.classes(), self.gd_n0_m3()
        for i, name in enumerate(self.track_names):
            cols[f"class_{name}"] = classes[i].astype(str)
            cols[f"gd_n0_{name}_m3"] = gd[i]
        return cols

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary: one row per segment (chainage in m, class and ``Gd(n0)`` in m³
        per track)."""
        return {"tracks": list(self.track_names), "notes": list(self.notes),
                "segments": column_records(self._columns())}

    def to_frame(self) -> Any:
        """:class:`pandas.DataFrame`, one row per segment."""
        return table_frame(self._columns())


def classify_segments(
    profile: Profile, *, segment_length: float = 100.0, **psd_options: object
) -> SegmentClasses:
    """ISO 8608 class of every track in consecutive segments of ``segment_length`` m.

    Each segment gets its own :func:`~roadvib.road.spectrum.psd` (options ``psd_options``; the
    longest wavelength is clipped to half the segment, said in ``notes``). A last segment
    shorter than half ``segment_length`` is merged into the previous one.
    """
    # imported here: roadvib.road.spectrum re-exports this module
    from roadvib.road.spectrum import psd

    segs = list(profile.segments(segment_length))
    if len(segs) > 1 and segs[-1].length < 0.5 * segment_length:
        last = profile.crop(segs[-2].start, None)
        segs = [*segs[:-2], last]
    fits, starts, ends = [], [], []
    notes: tuple[str, ...] = ()
    for i, seg in enumerate(segs):
        sp = psd(seg, **psd_options)  # type: ignore[arg-type]
        if i == 0:
            notes = sp.notes
        fits.append(tuple(classify(sp).values()))
        starts.append(seg.start)
        ends.append(seg.end)
    return SegmentClasses(np.asarray(starts), np.asarray(ends), profile.track_names,
                          tuple(fits), notes)
