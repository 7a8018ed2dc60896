"""Plausibility of road profiles and of the sampling an analysis needs, from the physics of
real roads.

Every reader of :mod:`roadvib.io` calls :func:`check_magnitudes` (unit errors shown by the
size and slope of the elevations) and :func:`check_roughness` (unit errors and corrupt
data shown by the roughness and the spikes) before it returns a profile, so every command
that reads a file (``iri``, ``analyze``, ``batch`` …) gets the same guards. Readers take
``check_plausibility=False`` to read such a file anyway (the CLI: ``--accept-implausible``).

A refusal is an :class:`ImplausibleProfileError`: its :attr:`~ImplausibleProfileError.reason`
is the message without the way past it. For a format that carries its units (OpenCRG
stores metres) the message suggests no other elevation unit (the CLI refuses
``--elevation-unit`` there): it says the file's own values are implausible for a paved
road and names the override.

Limits (all for a road a car can drive on):

* roughness: the IRI of paved roads lies within about 0.5 … 10 m/km, of unpaved and
  damaged roads up to about 20 m/km (WTP-46, the IRI scale). Above
  :data:`IRI_CEILING_M_PER_KM` the elevations are in a smaller unit than declared or
  corrupt. The ceiling holds for the whole road and for every stretch of
  :data:`IRI_CEILING_STRETCH_M` (any 100 m window, sliding by one sample, of the at most
  200 000 samples the guard analyses), so a short unusable stretch in a long smooth
  file is refused too (a KRC 2 in RMS course: 42 m/km overall, 78 m/km over its worst
  100 m); below :data:`IRI_FLOOR_M_PER_KM` with a declared unit smaller than the metre
  the elevations are in a larger unit. The message names the unit that brings the IRI
  nearest :data:`TYPICAL_IRI_M_PER_KM`.
* spikes: a second difference of the elevation above :data:`SPIKE_CEILING_M` between
  neighbouring samples (a 0.5 m step up and down) is no road feature: corrupt data.
* slope and size: :data:`MAX_MEDIAN_SLOPE`, :data:`MAX_ABS_ELEVATION`.

:func:`check_iri_sampling` holds the one rule every command applies before an IRI: the
spacing and length ASTM E1926 needs.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from roadvib.errors import AnalysisError, InputFileError
from roadvib.profile.quality import DataWarning

__all__ = [
    "IRI_CEILING_M_PER_KM",
    "IRI_CEILING_STRETCH_M",
    "IRI_FLOOR_M_PER_KM",
    "IRI_MAX_DX_M",
    "IRI_MIN_LENGTH_M",
    "SPIKE_CEILING_M",
    "ImplausibleProfileError",
    "check_iri_sampling",
    "check_magnitudes",
    "check_roughness",
    "estimate_iri",
    "iri_window",
    "judge_magnitudes",
    "judge_roughness",
    "likely_unit",
    "slope_pairs",
]

#: Median |Δz|/Δx above this (declared in metres) means the unit is wrong.
MAX_MEDIAN_SLOPE = 0.5
#: Largest plausible |elevation|, m (the highest road is below 6 km).
MAX_ABS_ELEVATION = 1.0e4
#: Sample spacing above this (m) draws a warning: distance unit probably wrong.
MAX_PLAUSIBLE_DX = 5.0
#: IRI above this (m/km) is no drivable road: wrong unit or corrupt data.
IRI_CEILING_M_PER_KM = 50.0
#: Length of the stretches (m) whose IRI must also stay below the ceiling.
IRI_CEILING_STRETCH_M = 100.0
#: IRI below this (m/km) with a declared unit below the metre: the unit is too small.
IRI_FLOOR_M_PER_KM = 0.05
#: Centre (geometric) of the IRI of real roads, m/km, used to pick the likely unit.
TYPICAL_IRI_M_PER_KM = 2.5
#: Second difference of neighbouring elevations above this (m) is a corrupt sample.
SPIKE_CEILING_M = 0.5
#: Largest sample interval for an IRI, m: 300 mm (12 in, 0.3048 m accepted), the
#: coarsest interval of the profile measurement ASTM E1926 assumes (its section on
#: longitudinal profile measurement; Sayers 1995, TRR 1501). The clause number was not
#: checked against the standard's text.
IRI_MAX_DX_M = 0.3048
#: Shortest profile for an IRI, m: the 11 m over which E1926 §8.3 takes the initial slope.
IRI_MIN_LENGTH_M = 11.0

#: Candidate elevation units and their size in metres.
_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254, "ft": 0.3048}
_WORDS = {"m": "metres", "cm": "centimetres", "mm": "millimetres", "in": "inches", "ft": "feet"}
_SAMPLES_FOR_IRI = 200_000
_OVERRIDE = ("to read it anyway: --accept-implausible (CLI) / check_plausibility=False "
             "(library)")


class ImplausibleProfileError(InputFileError):
    """A profile the plausibility guards refuse (roughness, spikes or size no road has).

    Parameters
    ----------
    path
        The file.
    reason
        What is implausible, without the way past it (kept as :attr:`reason`); the message
        adds the override.
    """

    def __init__(self, path: str | Path | None, reason: str) -> None:
        self.reason = reason
        super().__init__(path, f"{reason}; {_OVERRIDE}")


def check_iri_sampling(dx: float, length: float, *, where: str = "") -> None:
    """Refuse a profile whose spacing or length does not support an IRI (ASTM E1926).

    Parameters
    ----------
    dx
        Sample interval, m; at most :data:`IRI_MAX_DX_M`.
    length
        Profile length, m; at least :data:`IRI_MIN_LENGTH_M`.
    where
        Prefix of the message (the file).

    Raises
    ------
    AnalysisError
        Naming the limit and the clause.
    """
    pre = f"{where}: " if where else ""
    if dx > IRI_MAX_DX_M * (1 + 1e-9):
        raise AnalysisError(
            f"{pre}spacing {dx:g} m is too coarse for IRI: ASTM E1926 takes a profile "
            f"sampled at most 300 mm (12 in, {IRI_MAX_DX_M:g} m) apart; resampling cannot add "
            "the missing detail, measure finer")
    if length < IRI_MIN_LENGTH_M * (1 - 1e-9):
        raise AnalysisError(
            f"{pre}profile is {length:.3g} m long: IRI needs at least {IRI_MIN_LENGTH_M:g} m "
            "(ASTM E1926 §8.3 takes the initial slope over the first 11 m)")


def likely_unit(iri_m_per_km: float, declared: str) -> tuple[str, float] | None:
    """Unit (of m, cm, mm, in, ft) that brings an IRI computed in ``declared`` units
    nearest :data:`TYPICAL_IRI_M_PER_KM`, and the IRI it would give (m/km); ``None`` when
    ``declared`` is not one of them or the IRI is zero."""
    f_decl = _UNITS.get(declared)
    if f_decl is None or not iri_m_per_km > 0:
        return None
    best = min(_UNITS, key=lambda u: abs(np.log(iri_m_per_km * _UNITS[u] / f_decl
                                                / TYPICAL_IRI_M_PER_KM)))
    return best, iri_m_per_km * _UNITS[best] / f_decl


def estimate_iri(z: np.ndarray, dx: float) -> float:
    """IRI (m/km) of one track for the plausibility check: ASTM E1926 over at most
    200 000 contiguous samples from the middle, missing samples interpolated; ``nan``
    when the track is too short or too coarse for an IRI."""
    return _iri_and_worst_stretch(z, dx)[0]


def iri_window(n: int) -> tuple[int, int]:
    """First and stop index of the samples of an ``n``-sample track that the roughness
    guard analyses (at most 200 000 contiguous samples from the middle)."""
    i0 = max(0, (n - _SAMPLES_FOR_IRI) // 2)
    return i0, min(n, i0 + _SAMPLES_FOR_IRI)


def _iri_and_worst_stretch(z: np.ndarray, dx: float, *, n_total: int | None = None
                           ) -> tuple[float, float, float]:
    """IRI (m/km) as :func:`estimate_iri`, the largest IRI (m/km) of any
    :data:`IRI_CEILING_STRETCH_M` window of the same samples, and that window's start
    (m from the first sample of ``z``); ``nan`` as :func:`estimate_iri`. With
    ``n_total``, ``z`` is already the window (:func:`iri_window`) of a track of that many
    samples (a streaming reader)."""
    from roadvib.road.roughness import rectified_slope

    nan = (float("nan"),) * 3
    n = z.size if n_total is None else n_total
    if dx > 1.0 or n * dx < IRI_MIN_LENGTH_M:
        return nan
    i0, i1 = iri_window(n)
    w = np.array(z[i0:i1] if n_total is None else z, dtype=float)
    ok = np.isfinite(w)
    if ok.sum() < max(10, w.size // 2):
        return nan
    if not ok.all():
        idx = np.arange(w.size)
        w[~ok] = np.interp(idx[~ok], idx[ok], w[ok])
    try:
        rs = rectified_slope(w, dx)  # 1000 * mean = the IRI of the track (m/km)
    except (AnalysisError, ValueError):
        return nan
    if not rs.size:
        return nan
    overall = 1000.0 * float(rs.mean())
    m = max(1, round(IRI_CEILING_STRETCH_M / dx))
    if m >= rs.size:
        return overall, overall, float(i0 * dx)
    c = np.concatenate(([0.0], np.cumsum(rs)))
    window = c[m:] - c[:-m]
    j = int(np.argmax(window))
    return overall, 1000.0 * float(window[j]) / m, float((i0 + j) * dx)


def _max_second_difference(z: np.ndarray) -> tuple[float, int]:
    """Largest |z[i-1] - 2 z[i] + z[i+1]| (m) and its index ``i``, in blocks."""
    best, at = 0.0, -1
    block = 1 << 20
    for s in range(0, max(z.size - 2, 0), block):
        w = z[s : s + block + 2]
        d2 = np.abs(w[:-2] - 2 * w[1:-1] + w[2:])
        if not d2.size:
            continue
        with np.errstate(invalid="ignore"):
            k = int(np.nanargmax(d2)) if np.isfinite(d2).any() else -1
        if k >= 0 and d2[k] > best:
            best, at = float(d2[k]), s + k + 1
    return best, at


def check_roughness(z: np.ndarray, dx: float, *, path: str | Path | None,
                    units: Sequence[str], track_names: Sequence[str],
                    start: float = 0.0, units_in_file: bool = False) -> None:
    """Refuse elevations whose roughness or spikes no road has (wrong unit, corrupt data).

    Parameters
    ----------
    z
        ``(n_tracks, n)`` elevations, m (missing samples ``NaN``).
    dx
        Sample interval, m (median for an irregular grid).
    path
        For messages.
    units
        Declared elevation unit of each track (``"m"``, ``"mm"`` …).
    track_names
        For messages.
    start
        Chainage of the first sample, m.
    units_in_file
        The format carries its units (OpenCRG): suggest no other elevation unit.

    Raises
    ------
    ImplausibleProfileError
        Naming the track, the IRI or spike, the likely unit and the ``--elevation-unit``
        to give (for a format with its own units: that the file's values are implausible),
        and the override.
    """
    for k, row in enumerate(z):
        spike, at = _max_second_difference(row)
        r, worst, at_worst = _iri_and_worst_stretch(row, dx)
        judge_roughness(k, spike, at, r, worst, at_worst, dx=dx, path=path, units=units,
                        track_names=track_names, start=start, units_in_file=units_in_file)


def judge_roughness(k: int, spike: float, at: int, r: float, worst: float, at_worst: float,
                    *, dx: float, path: str | Path | None, units: Sequence[str],
                    track_names: Sequence[str], start: float = 0.0,
                    units_in_file: bool = False) -> None:
    """The verdict of :func:`check_roughness` on track ``k`` from its figures: largest
    second difference ``spike`` (m) at sample ``at``, IRI ``r`` and worst stretch IRI
    ``worst`` (m/km) starting ``at_worst`` m after the first sample (a streaming reader
    computes them chunk by chunk). Raises :class:`ImplausibleProfileError`."""
    name = track_names[k] if k < len(track_names) else f"track {k + 1}"
    unit = units[k] if k < len(units) else "m"
    guess = likely_unit(r, unit) if np.isfinite(r) else None
    if np.isfinite(r) and r > IRI_CEILING_M_PER_KM:
        ceiling = f"real roads stay below {IRI_CEILING_M_PER_KM:g} m/km"
        if units_in_file:
            raise ImplausibleProfileError(
                path, f"track {name!r}: IRI {r:.4g} m/km: the file's own values (the format "
                f"stores metres) are implausible for a paved road ({ceiling}): corrupt data "
                "or an off-road test course")
        hint = ""
        if guess is not None and guess[0] != unit:
            hint = (f"; read in {_WORDS[guess[0]]} it would be {guess[1]:.3g} m/km: give "
                    f"elevation_unit='{guess[0]}' (CLI --elevation-unit {guess[0]})")
        raise ImplausibleProfileError(
            path, f"track {name!r}: IRI {r:.4g} m/km with elevations in {unit} is no road "
            f"({ceiling}){hint}; or the data is corrupt or an off-road test course")
    if np.isfinite(worst) and worst > IRI_CEILING_M_PER_KM:
        where = (f"IRI {worst:.4g} m/km over the {IRI_CEILING_STRETCH_M:g} m from "
                 f"{start + at_worst:.6g} m (whole track {r:.3g} m/km)")
        if units_in_file:
            cause = ("the file's own values (the format stores metres) are implausible "
                     "for a paved road")
            causes = "corrupt data or an off-road test course"
        else:
            cause = f"with elevations in {unit} is no road"
            causes = "corrupt data, a wrong elevation unit or an off-road test course"
        raise ImplausibleProfileError(
            path, f"track {name!r}: {where}: {cause} (no {IRI_CEILING_STRETCH_M:g} m of "
            f"real road exceeds {IRI_CEILING_M_PER_KM:g} m/km): {causes}")
    if spike > SPIKE_CEILING_M:
        cause = ("corrupt data or a test surface" if units_in_file
                 else "corrupt data or a wrong elevation unit")
        raise ImplausibleProfileError(
            path, f"track {name!r}: a spike of {spike:.4g} m at {start + at * dx:.6g} m "
            f"(second difference of neighbouring samples; no road feature exceeds "
            f"{SPIKE_CEILING_M:g} m): {cause}")
    if (not units_in_file and np.isfinite(r) and 0 < r < IRI_FLOOR_M_PER_KM
            and _UNITS.get(unit, 1.0) < 1.0 and guess is not None and guess[0] != unit):
        raise ImplausibleProfileError(
            path, f"track {name!r}: IRI {r:.3g} m/km with elevations in {unit} is smoother "
            f"than any road; read in {_WORDS[guess[0]]} it would be {guess[1]:.3g} m/km: "
            f"give elevation_unit='{guess[0]}' (CLI --elevation-unit {guess[0]})")


def check_magnitudes(x: np.ndarray | None, z: np.ndarray, *, path: str | Path | None,
                     units: Sequence[str], dx: float | None = None) -> None:
    """Refuse elevations whose size shows a wrong unit (mm declared as m); warn on a very
    coarse spacing. ``x`` in m, ``z`` ``(n_tracks, n)`` in m, ``units`` as declared."""
    # reductions without big temporaries (files may hold 10^7 samples)
    with np.errstate(invalid="ignore"):
        hi = np.fmax.reduce(z, axis=None) if z.size else np.nan
        lo = np.fmin.reduce(z, axis=None) if z.size else np.nan
    n = z.shape[-1]
    idx = slope_pairs(n)
    dz = None
    dxs = None
    if idx is not None:
        if idx.size == n - 1:  # every pair: slices, the same differences
            dz = [np.abs(row[1:] - row[:-1]) for row in z]
            dxs = np.diff(x) if x is not None else None
        else:
            dz = [np.abs(row[idx + 1] - row[idx]) for row in z]
            dxs = x[idx + 1] - x[idx] if x is not None else None
        if dxs is None:
            dxs = np.full(idx.size, float(dx or 1.0))
    judge_magnitudes(float(hi), float(lo), dz, dxs, path=path, units=units)


def slope_pairs(n: int) -> np.ndarray | None:
    """Indices ``i`` of the neighbour pairs ``(i, i + 1)`` whose slopes
    :func:`check_magnitudes` takes (at most 200 000 evenly spread), ``None`` below 3
    samples."""
    if n < 3:
        return None
    return np.arange(0, n - 1, max(1, (n - 1) // 200_000), dtype=np.intp)


def judge_magnitudes(hi: float, lo: float, dz: Sequence[np.ndarray] | None,
                     dxs: np.ndarray | None, *, path: str | Path | None,
                     units: Sequence[str]) -> None:
    """The verdict of :func:`check_magnitudes` from its figures: largest and smallest
    elevation (m, ``nan`` ignored), per track the ``|dz|`` (m) of the pairs of
    :func:`slope_pairs` and their spacings ``dxs`` (m). Raises InputFileError, warns
    :class:`DataWarning` on a coarse spacing."""
    zmax = float(np.nanmax([abs(hi), abs(lo)])) if np.isfinite([hi, lo]).any() else 0.0
    if zmax > MAX_ABS_ELEVATION:
        raise InputFileError(
            path, f"elevation up to {zmax:.6g} m is not plausible for a road "
            f"(declared unit {'/'.join(sorted(set(units)))}); give the right unit, "
            "e.g. elevation_unit='mm' (CLI --elevation-unit mm)"
        )
    if dz is not None and dxs is not None:
        for k, d in enumerate(dz):
            ok = np.isfinite(d)
            n_ok = int(np.count_nonzero(ok))
            if n_ok < 2:
                continue
            ratio = d / dxs if n_ok == d.size else d[ok] / dxs[ok]
            slope = _median_above(ratio, MAX_MEDIAN_SLOPE)
            if slope is not None:
                raise InputFileError(
                    path, f"track {k + 1}: elevation changes by a median {slope:.3g} m per metre "
                    f"between samples (declared unit {units[k]}): a road cannot be that steep; is "
                    "the elevation in mm? give elevation_unit='mm' (CLI --elevation-unit mm)"
                )
        dx = _median_above(dxs, MAX_PLAUSIBLE_DX)
        if dx is not None:
            warnings.warn(
                f"{path}: sample spacing {dx:g} m is coarse for a road profile; is the "
                "distance unit right (distance_unit=)?", DataWarning, stacklevel=5,
            )


def _median_above(v: np.ndarray, limit: float) -> float | None:
    """``numpy.median(v)`` when it exceeds ``limit``, else ``None``. The median cannot
    exceed ``limit`` when fewer than ``m - m // 2`` of the ``m`` values do (the middle
    value, or both middle values, are then at most ``limit``; a ``NaN`` makes the median
    ``NaN``, which exceeds nothing): one comparison pass decides, and the median (a
    partition) is computed, as before, only for the message."""
    m = v.size
    if not m or int(np.count_nonzero(v > limit)) < m - m // 2:
        return None
    med = float(np.median(v))
    return med if med > limit else None
