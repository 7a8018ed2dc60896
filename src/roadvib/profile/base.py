"""The :class:`Profile` data object: a longitudinal road profile on a uniform grid.

A profile holds one or more tracks (wheel paths) of elevation in metres sampled at
a uniform spacing ``dx`` (m) from a start chainage ``start`` (m). It is frozen: every
operation returns a new profile. It does no I/O (see :mod:`roadvib.io`).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from roadvib.errors import ParameterError
from roadvib.limits import check_allocation
from roadvib.vocab import ProfileDetrend, ResampleMethod

__all__ = ["Event", "Profile"]

_UNIFORM_RTOL = 1e-6


@dataclass(frozen=True)
class Event:
    """A marker along the road (bridge, junction, operator note).

    Attributes
    ----------
    chainage_m
        Position along the road, m.
    label
        Free text.
    latitude, longitude
        Optional WGS84 position in degrees.
    """

    chainage_m: float
    label: str
    latitude: float | None = None
    longitude: float | None = None


@dataclass(frozen=True, eq=False)
class Profile:
    """Longitudinal road profile: ``n_tracks`` elevation tracks on a uniform grid.

    Use :meth:`from_arrays` (uniform grid) or :meth:`from_samples` (distance column,
    possibly irregular) rather than the constructor.

    Attributes
    ----------
    elevation
        Elevations, m, shape ``(n_tracks, n_samples)``; read-only. Distance is the last axis.
    dx
        Sample spacing, m (> 0).
    start
        Chainage of the first sample, m.
    track_names
        One name per track, e.g. ``("left", "right")``.
    name
        Human-readable name (file stem by default).
    metadata
        Read-only mapping: ``source_file``, ``date``, ``original_units`` and any
        format-specific header fields the reader kept.
    events
        Markers along the road.
    gps
        Optional ``(n_samples, 2)`` array of latitude, longitude (degrees) per sample.
    """

    elevation: np.ndarray
    dx: float
    start: float = 0.0
    track_names: tuple[str, ...] = ("left",)
    name: str = ""
    metadata: Mapping[str, Any] = field(default_factory=dict)
    events: tuple[Event, ...] = ()
    gps: np.ndarray | None = None

    def __post_init__(self) -> None:
        z = np.array(self.elevation, dtype=float, copy=True)
        if z.ndim == 1:
            z = z[np.newaxis, :]
        if z.ndim != 2:
            raise ParameterError("elevation", f"must be 1-D or 2-D (tracks x samples), got {z.ndim}-D")
        if z.shape[1] < 2:
            raise ParameterError("elevation", f"a profile needs at least 2 samples, got {z.shape[1]}")
        dx = float(self.dx)
        if not np.isfinite(dx) or dx <= 0:
            raise ParameterError("dx", f"sample spacing must be > 0 m, got {self.dx!r}")
        if not np.isfinite(self.start):
            raise ParameterError("start", f"start chainage must be finite, got {self.start!r}")
        names = tuple(str(n) for n in self.track_names)
        if len(names) != z.shape[0]:
            raise ParameterError(
                "track_names", f"{len(names)} names for {z.shape[0]} tracks: {names!r}"
            )
        if len(set(names)) != len(names):
            raise ParameterError("track_names", f"duplicate track names {names!r}")
        z.setflags(write=False)
        object.__setattr__(self, "elevation", z)
        object.__setattr__(self, "dx", dx)
        object.__setattr__(self, "start", float(self.start))
        object.__setattr__(self, "track_names", names)
        object.__setattr__(self, "metadata", MappingProxyType(dict(self.metadata)))
        object.__setattr__(self, "events", tuple(self.events))
        if self.gps is not None:
            g = np.array(self.gps, dtype=float, copy=True)
            if g.shape != (z.shape[1], 2):
                raise ParameterError("gps", f"must have shape (n_samples, 2), got {g.shape}")
            g.setflags(write=False)
            object.__setattr__(self, "gps", g)

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_arrays(
        cls,
        elevation: np.ndarray | Sequence[float] | Mapping[str, np.ndarray],
        dx: float,
        *,
        start: float = 0.0,
        track_names: Sequence[str] | None = None,
        name: str = "",
        metadata: Mapping[str, Any] | None = None,
        events: Sequence[Event] = (),
    ) -> Profile:
        """Build a profile from elevations on a uniform grid.

        Parameters
        ----------
        elevation
            Elevations in m: a 1-D array (one track), a ``(n_tracks, n)`` array, or a
            mapping ``{track_name: array}``.
        dx
            Sample spacing, m.
        start
            Chainage of the first sample, m.
        track_names
            Names of the tracks (default ``left``, ``right``, ``track3`` …).
        """
        if isinstance(elevation, Mapping):
            track_names = list(elevation.keys())
            arrays = [np.asarray(v, dtype=float) for v in elevation.values()]
            if len({a.shape for a in arrays}) != 1:
                raise ParameterError("elevation", "all tracks must have the same length")
            z = np.vstack(arrays)
        else:
            z = np.atleast_2d(np.asarray(elevation, dtype=float))
        if track_names is None:
            default = ["left", "right"] + [f"track{i + 1}" for i in range(2, z.shape[0])]
            track_names = default[: z.shape[0]]
        return cls(z, dx, start, tuple(track_names), name, dict(metadata or {}), tuple(events))

    @classmethod
    def from_samples(
        cls,
        distance: np.ndarray | Sequence[float],
        elevation: np.ndarray | Sequence[float] | Mapping[str, np.ndarray],
        *,
        resample_dx: float | None = None,
        track_names: Sequence[str] | None = None,
        name: str = "",
        metadata: Mapping[str, Any] | None = None,
        events: Sequence[Event] = (),
    ) -> Profile:
        """Build a profile from a distance column and elevation column(s).

        The distances must be strictly increasing. When they are uniform (to a relative
        tolerance of 1e-6 of the mean spacing) they are used as they are. Irregular
        spacing is never resampled silently: pass ``resample_dx`` to resample every track
        onto a uniform grid of that spacing (m) starting at the first distance, by linear
        interpolation between the neighbouring samples (no extrapolation; the grid stops
        at or before the last distance). Without it an irregular grid raises
        :class:`~roadvib.errors.ParameterError`.

        Parameters
        ----------
        distance
            Chainage of each sample, m, strictly increasing.
        elevation
            Elevations, m (see :meth:`from_arrays`).
        resample_dx
            Spacing, m, of the uniform grid to resample onto (also applied to uniform input).
        """
        x = np.asarray(distance, dtype=float)
        if isinstance(elevation, Mapping):
            track_names = list(elevation.keys())
            z = np.vstack([np.asarray(v, dtype=float) for v in elevation.values()])
        else:
            z = np.atleast_2d(np.asarray(elevation, dtype=float))
        if x.ndim != 1 or z.shape[-1] != x.size:
            raise ParameterError("distance", f"{x.size} distances for {z.shape[-1]} elevations")
        if x.size < 2:
            raise ParameterError("distance", "a profile needs at least 2 samples")
        step = np.diff(x)
        if np.any(~np.isfinite(step)) or np.any(step <= 0):
            i = int(np.flatnonzero(~(step > 0))[0])
            raise ParameterError(
                "distance",
                f"distances must be strictly increasing: sample {i + 2} ({x[i + 1]!r} m) "
                f"follows {x[i]!r} m",
            )
        mean = (x[-1] - x[0]) / (x.size - 1)
        uniform = bool(np.all(np.abs(step - mean) <= _UNIFORM_RTOL * mean))
        meta = dict(metadata or {})
        if resample_dx is None:
            if not uniform:
                raise ParameterError(
                    "distance",
                    f"irregular spacing ({step.min():.6g} … {step.max():.6g} m); resample it "
                    "explicitly (resample_dx=, CLI --resample DX)",
                )
            return cls.from_arrays(
                z, mean, start=float(x[0]), track_names=track_names, name=name,
                metadata=meta, events=events,
            )
        if not (np.isfinite(resample_dx) and resample_dx > 0):
            raise ParameterError("resample_dx", f"must be > 0 m, got {resample_dx!r}")
        check_allocation(((x[-1] - x[0]) / resample_dx + 1) * (z.shape[0] + 1), 16.0,
                         parameter="resample_dx (CLI --resample)", what="resampled values",
                         hint="resample to a coarser spacing")
        n = int(np.floor((x[-1] - x[0]) / resample_dx + 1e-9)) + 1
        xi = x[0] + resample_dx * np.arange(n)
        zi = np.vstack([np.interp(xi, x, row) for row in z])
        meta["resampled_from"] = "irregular" if not uniform else f"uniform dx={mean:.6g} m"
        meta["resample_method"] = "linear interpolation"
        return cls.from_arrays(
            zi, resample_dx, start=float(x[0]), track_names=track_names, name=name,
            metadata=meta, events=events,
        )

    # ------------------------------------------------------------------ derived axes
    @property
    def n_samples(self) -> int:
        """Number of samples per track."""
        return int(self.elevation.shape[1])

    @property
    def n_tracks(self) -> int:
        """Number of tracks."""
        return int(self.elevation.shape[0])

    @property
    def length(self) -> float:
        """Profile length, m: ``(n_samples - 1) * dx``."""
        return (self.n_samples - 1) * self.dx

    @property
    def end(self) -> float:
        """Chainage of the last sample, m."""
        return self.start + self.length

    @property
    def distance(self) -> np.ndarray:
        """Chainage of every sample, m."""
        return self.start + self.dx * np.arange(self.n_samples)

    def __repr__(self) -> str:
        return (
            f"Profile(name={self.name!r}, tracks={self.track_names}, n={self.n_samples}, "
            f"dx={self.dx:g} m, start={self.start:g} m, length={self.length:g} m)"
        )

    # ------------------------------------------------------------------ operations
    def _with(self, elevation: np.ndarray, **changes: Any) -> Profile:
        gps = changes.pop("gps", None if self.gps is None else self.gps)
        if gps is not None and gps.shape[0] != elevation.shape[-1]:
            gps = None
        return replace(self, elevation=elevation, gps=gps, **changes)

    def track_index(self, track: str | int) -> int:
        """Index of a track given by name or 0-based index (negative indices are refused,
        so a mistyped ``--track -1`` does not silently take the last track)."""
        if isinstance(track, bool):
            raise ParameterError("track", f"a track name or index, got {track!r}")
        if isinstance(track, int | np.integer):
            if not 0 <= track < self.n_tracks:
                raise ParameterError(
                    "track", f"index {track} out of range: tracks are numbered 0 … "
                    f"{self.n_tracks - 1} ({', '.join(self.track_names)})")
            return int(track)
        try:
            return self.track_names.index(track)
        except ValueError:
            raise ParameterError(
                "track", f"no track {track!r}; this profile has {', '.join(self.track_names)}"
            ) from None

    def track(self, track: str | int) -> np.ndarray:
        """Elevation array (m) of one track, by name or index."""
        return self.elevation[self.track_index(track)]

    def select(self, *tracks: str | int) -> Profile:
        """Profile with only the given tracks (names or indices), in that order."""
        idx = [self.track_index(t) for t in tracks]
        return replace(
            self, elevation=self.elevation[idx], track_names=tuple(self.track_names[i] for i in idx)
        )

    def crop(self, start: float | None = None, end: float | None = None) -> Profile:
        """Samples with chainage in ``[start, end]`` (m, inclusive; ``None`` = profile end)."""
        x = self.distance
        lo = self.start if start is None else start
        hi = self.end if end is None else end
        tol = 1e-9 * max(1.0, abs(self.end))
        keep = np.flatnonzero((x >= lo - tol) & (x <= hi + tol))
        if keep.size < 2:
            raise ParameterError(
                "crop", f"range {lo:g}…{hi:g} m keeps fewer than 2 samples of {self.start:g}…{self.end:g} m"
            )
        i0, i1 = int(keep[0]), int(keep[-1]) + 1
        gps = None if self.gps is None else self.gps[i0:i1]
        ev = tuple(e for e in self.events if x[i0] - tol <= e.chainage_m <= x[i1 - 1] + tol)
        return self._with(self.elevation[:, i0:i1], start=float(x[i0]), gps=gps, events=ev)

    def resample(self, dx: float, *, method: ResampleMethod = "linear") -> Profile:
        """Resample onto a uniform grid of spacing ``dx`` (m) from the same start.

        ``"linear"`` interpolates between neighbouring samples. ``"average"`` (only for
        ``dx`` an integer multiple of the current spacing) averages each block of
        samples centred on the new sample, as profilers do when they decimate.
        """
        if not (np.isfinite(dx) and dx > 0):
            raise ParameterError("dx", f"must be > 0 m, got {dx!r}")
        check_allocation((self.length / dx + 1) * (self.n_tracks + 1), 16.0,
                         parameter="dx (CLI --resample)", what="resampled values",
                         hint="resample to a coarser spacing")
        if method == "average":
            k = dx / self.dx
            ki = round(k)
            if abs(k - ki) > 1e-9 * k or ki < 1:
                raise ParameterError("dx", f"'average' needs a multiple of {self.dx:g} m, got {dx:g}")
            nb = self.n_samples // ki
            z = self.elevation[:, : nb * ki].reshape(self.n_tracks, nb, ki).mean(axis=2)
            return self._with(
                z, dx=float(dx), start=self.start + 0.5 * (ki - 1) * self.dx, gps=None
            )
        if method != "linear":
            raise ParameterError("method", f"unknown resampling method {method!r} (linear, average)")
        n = int(np.floor(self.length / dx + 1e-9)) + 1
        if n < 2:
            raise ParameterError("dx", f"{dx:g} m leaves fewer than 2 samples over {self.length:g} m")
        x = self.distance
        xi = self.start + dx * np.arange(n)
        z = np.vstack([np.interp(xi, x, row) for row in self.elevation])
        return self._with(z, dx=float(dx), gps=None)

    def detrend(self, kind: ProfileDetrend = "linear") -> Profile:
        """Remove the mean (``"mean"``) or the least-squares line (``"linear"``: offset and
        grade) from every track."""
        from scipy.signal import detrend as _detrend

        if kind not in ("mean", "linear"):
            raise ParameterError("kind", f"unknown detrend {kind!r} (mean, linear)")
        z = _detrend(self.elevation, axis=-1, type="constant" if kind == "mean" else "linear")
        return self._with(z)

    def segments(self, length: float, *, keep_partial: bool = True) -> Iterator[Profile]:
        """Split into consecutive segments of ``length`` metres.

        Segment ``k`` covers chainage ``[start + k·length, start + (k+1)·length]``; adjacent
        segments share their boundary sample. A shorter last segment is yielded when
        ``keep_partial`` (check ``segment.length < length``).
        """
        if length <= 0:
            raise ParameterError("length", f"segment length must be > 0 m, got {length!r}")
        per = length / self.dx
        k = 0
        while True:
            i0 = round(k * per)
            if i0 >= self.n_samples - 1:
                return
            i1 = min(round((k + 1) * per), self.n_samples - 1)
            if i1 - i0 < round(per) and not keep_partial:
                return
            yield self._with(
                self.elevation[:, i0 : i1 + 1],
                start=self.start + i0 * self.dx,
                gps=None if self.gps is None else self.gps[i0 : i1 + 1],
            )
            k += 1

    def with_elevation(self, elevation: np.ndarray, **changes: Any) -> Profile:
        """Same grid and metadata with new elevations (m), e.g. after filtering."""
        return self._with(np.atleast_2d(np.asarray(elevation, dtype=float)), **changes)
