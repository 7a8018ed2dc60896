"""Quality checks of road profiles: missing samples (gaps), spikes, implausible values.

Readers in :mod:`roadvib.io` mark missing samples (empty cells, ``NaN``, sentinel values
such as ``-9999``) as ``NaN`` and call :func:`handle_gaps`; :func:`find_gaps` and
:func:`find_spikes` report what a file holds (``roadvib info``).

Definitions
-----------
gap
    A run of consecutive missing samples in a track. Its *length* is the distance
    between the valid samples on either side (``(k + 1)·dx`` for ``k`` missing samples on
    a uniform grid): the span over which the road is not known. A gap at the start or end
    of a track has no valid sample on one side; its length is measured to the profile end.
spike
    A sample whose second difference is more than ``threshold`` robust standard deviations
    (1.4826 × median absolute deviation of the second differences) from zero *and* more
    than ``min_height`` (m) — a typical laser dropout or a stone.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from roadvib.errors import ParameterError
from roadvib.profile import Profile
from roadvib.vocab import OnGaps

__all__ = [
    "DataWarning",
    "Gap",
    "Spike",
    "fill_gaps",
    "find_gaps",
    "find_spikes",
    "handle_gaps",
    "split_at_gaps",
]


class DataWarning(UserWarning):
    """The data is usable but something in it deserves attention (edge gaps cropped,
    suspicious spacing…). Turn into errors with ``warnings.simplefilter("error", DataWarning)``."""


@dataclass(frozen=True)
class Gap:
    """A run of missing samples in one track.

    Attributes
    ----------
    track
        Track name.
    start_m, end_m
        Chainage of the first and last missing sample, m.
    n_samples
        Number of missing samples.
    length_m
        Distance between the valid samples either side (to the profile end for an edge gap), m.
    edge
        True when the gap touches the start or the end of the profile.
    """

    track: str
    start_m: float
    end_m: float
    n_samples: int
    length_m: float
    edge: bool


@dataclass(frozen=True)
class Spike:
    """An isolated outlier: track, chainage (m), height of the second difference (m)."""

    track: str
    chainage_m: float
    height_m: float


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Start and stop (exclusive) indices of the runs of True in a 1-D mask."""
    if not mask.any():
        return []
    d = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    starts = np.flatnonzero(d == 1)
    stops = np.flatnonzero(d == -1)
    return list(zip(starts.tolist(), stops.tolist(), strict=True))


def _gaps_of(x: np.ndarray, z: np.ndarray, track: str) -> list[Gap]:
    n = x.size
    out = []
    for i0, i1 in _runs(~np.isfinite(z)):
        left = x[i0 - 1] if i0 > 0 else x[0]
        right = x[i1] if i1 < n else x[-1]
        out.append(
            Gap(track, float(x[i0]), float(x[i1 - 1]), i1 - i0, float(right - left),
                i0 == 0 or i1 == n)
        )
    return out


def find_gaps(profile: Profile) -> list[Gap]:
    """List the runs of missing (non-finite) samples of every track.

    Parameters
    ----------
    profile
        Profile whose missing samples are ``NaN``.

    Returns
    -------
    list of Gap
        In track order, then chainage order.
    """
    x = profile.distance
    gaps: list[Gap] = []
    for name, z in zip(profile.track_names, profile.elevation, strict=True):
        gaps.extend(_gaps_of(x, z, name))
    return gaps


def fill_samples(
    x: np.ndarray, z: np.ndarray, *, max_length: float
) -> tuple[np.ndarray, list[Gap]]:
    """Linearly interpolate the interior gaps of one track no longer than ``max_length`` m.

    Works on any increasing grid ``x`` (m). Returns the filled copy and the gaps that
    remain (longer ones and edge gaps).
    """
    z = np.array(z, dtype=float, copy=True)
    remaining = []
    for g, (i0, i1) in zip(_gaps_of(x, z, ""), _runs(~np.isfinite(z)), strict=True):
        if not g.edge and g.length_m <= max_length * (1 + 1e-9):
            z[i0:i1] = np.interp(x[i0:i1], [x[i0 - 1], x[i1]], [z[i0 - 1], z[i1]])
        else:
            remaining.append(g)
    return z, remaining


def fill_gaps(profile: Profile, max_length: float) -> Profile:
    """Fill interior gaps up to ``max_length`` (m) by linear interpolation.

    Longer gaps and gaps at the ends stay ``NaN`` (see :func:`split_at_gaps`).

    Parameters
    ----------
    profile
        Profile with missing samples as ``NaN``.
    max_length
        Longest gap to fill, m, measured between the valid samples either side.
    """
    if not max_length >= 0:
        raise ParameterError("fill_gaps", f"maximum gap length must be >= 0 m, got {max_length!r}")
    x = profile.distance
    z = np.vstack([fill_samples(x, row, max_length=max_length)[0] for row in profile.elevation])
    return profile.with_elevation(z)


def split_at_gaps(profile: Profile, *, min_length: float = 0.0) -> list[Profile]:
    """Split a profile into the pieces where every track is valid.

    Parameters
    ----------
    profile
        Profile with missing samples as ``NaN``.
    min_length
        Pieces shorter than this (m) are dropped.

    Returns
    -------
    list of Profile
        Consecutive valid pieces (each keeps its own start chainage).
    """
    ok = np.all(np.isfinite(profile.elevation), axis=0)
    pieces = []
    for i0, i1 in _runs(ok):
        if i1 - i0 < 2 or (i1 - i0 - 1) * profile.dx < min_length:
            continue
        x0 = profile.start + i0 * profile.dx
        pieces.append(profile.crop(x0, profile.start + (i1 - 1) * profile.dx))
    return pieces


def _describe(gaps: list[Gap], limit: int = 3) -> str:
    parts = [
        f"{g.track + ' ' if g.track else ''}{g.start_m:g}…{g.end_m:g} m "
        f"({g.n_samples} sample{'s' if g.n_samples > 1 else ''}, {g.length_m:g} m)"
        for g in gaps[:limit]
    ]
    more = f" and {len(gaps) - limit} more" if len(gaps) > limit else ""
    return "; ".join(parts) + more


def handle_gaps(
    distance: np.ndarray,
    elevation: np.ndarray,
    track_names: tuple[str, ...] | list[str],
    *,
    fill_gaps: float | None,
    on_gaps: OnGaps = "error",
    where: str = "",
) -> tuple[np.ndarray, np.ndarray]:
    """Apply the gap policy of the readers to samples on any increasing grid.

    Parameters
    ----------
    distance
        Chainage of each sample, m.
    elevation
        ``(n_tracks, n)`` elevations, m, missing samples ``NaN``.
    track_names
        For messages.
    fill_gaps
        ``None``: do not fill. A length (m): fill interior gaps up to that length; missing
        samples at the start or end are cropped off with a :class:`DataWarning`.
    on_gaps
        ``"error"``: remaining gaps raise; ``"keep"``: they stay ``NaN`` (for reporting
        or :func:`split_at_gaps`).
    where
        Prefix of the error message (the file name).

    Returns
    -------
    distance, elevation
        Possibly cropped and filled copies.

    Raises
    ------
    ValueError
        With the gap list, if gaps remain and ``on_gaps == "error"``; readers re-raise it as
        :class:`~roadvib.errors.InputFileError`.
    """
    if on_gaps not in ("error", "keep"):
        raise ParameterError("on_gaps", f"must be 'error' or 'keep', got {on_gaps!r}")
    x = np.asarray(distance, dtype=float)
    z = np.array(elevation, dtype=float, copy=False)
    bad = ~np.isfinite(z)
    if not bad.any():
        return x, z
    if fill_gaps is not None:
        if not fill_gaps >= 0:
            raise ParameterError("fill_gaps", f"maximum gap length must be >= 0 m, got {fill_gaps!r}")
        ok = np.flatnonzero(np.all(~bad, axis=0))
        if ok.size < 2:
            raise ValueError("fewer than 2 samples where every track has a value")
        i0, i1 = int(ok[0]), int(ok[-1]) + 1
        if i0 > 0 or i1 < x.size:
            warnings.warn(
                f"{where}missing samples at the ends cropped: profile now {x[i0]:g}…{x[i1 - 1]:g} m",
                DataWarning, stacklevel=3,
            )
        x, z = x[i0:i1], z[:, i0:i1]
        rows = []
        remaining: list[Gap] = []
        for name, row in zip(track_names, z, strict=True):
            filled, rest = fill_samples(x, row, max_length=fill_gaps)
            rows.append(filled)
            remaining.extend(Gap(name, g.start_m, g.end_m, g.n_samples, g.length_m, g.edge)
                             for g in rest)
        z = np.vstack(rows)
        if remaining and on_gaps == "error":
            raise ValueError(
                f"{len(remaining)} gap(s) longer than --fill-gaps {fill_gaps:g} m: "
                f"{_describe(remaining)}; split the profile at the gaps "
                "(roadvib.profile.quality.split_at_gaps) or allow longer gaps"
            )
        return x, z
    if on_gaps == "error":
        gaps = [g for name, row in zip(track_names, z, strict=True) for g in _gaps_of(x, row, name)]
        raise ValueError(
            f"{int(bad.sum())} missing sample(s) in {len(gaps)} gap(s): {_describe(gaps)}; "
            "interpolate short gaps with fill_gaps=MAX_LENGTH (CLI --fill-gaps 0.5m)"
        )
    return x, z


def find_spikes(
    profile: Profile, *, threshold: float = 8.0, min_height: float = 0.005
) -> list[Spike]:
    """Find isolated spikes (single-sample outliers) in every track.

    A sample is a spike when ``|z[i-1] - 2 z[i] + z[i+1]|`` exceeds both ``threshold``
    robust standard deviations of the second differences of its track and
    ``min_height`` (m), and it is the largest such value among its neighbours.

    Parameters
    ----------
    profile
        Profile (missing samples are ignored).
    threshold
        Multiple of the robust standard deviation (1.4826·MAD).
    min_height
        Smallest second difference reported, m (default 5 mm).
    """
    out = []
    x = profile.distance
    for name, z in zip(profile.track_names, profile.elevation, strict=True):
        if z.size < 3:
            continue
        d2 = np.abs(z[:-2] - 2 * z[1:-1] + z[2:])
        finite = np.isfinite(d2)
        if finite.sum() < 3:
            continue
        med = np.median(d2[finite])
        sigma = 1.4826 * np.median(np.abs(d2[finite] - med)) + 1e-15
        limit = max(threshold * sigma + med, min_height)
        cand = np.flatnonzero(finite & (d2 > limit))
        for i in cand:
            lo, hi = max(i - 1, 0), min(i + 2, d2.size)
            if d2[i] >= np.nanmax(d2[lo:hi]):
                out.append(Spike(name, float(x[i + 1]), float(d2[i])))
    return out
