"""Profile Index (PI) from a simulated California profilograph (Caltrans CT 526, ASTM E1274).

The California profilograph is a 25 ft (7.62 m) frame on wheels at both ends; a wheel at
its centre records the height of the pavement relative to the frame. roadvib simulates
it on a measured profile and reduces the trace as CT 526 does:

1. **Trace** ``t(x) = y(x) - (y(x - L/2) + y(x + L/2)) / 2``: the centre wheel relative
   to the line through the two supports (the frame's 12 support wheels are represented
   by their two ends, the usual simulation when the wheel bogies are not modelled).
   Defined where the frame fits on the profile (``L/2`` from each end).
2. **Smoothing**: a 2 ft (0.61 m) centred moving average of the trace, standing in for
   CT 526's removal of spikes shorter than 2 ft (ProVAL applies a low-pass too;
   ``smoothing=0`` turns it off).
3. **Blanking band** of total width ``B`` (0, 0.1 in = 2.54 mm or 0.2 in = 5.08 mm)
   centred on the trace's mean over the segment. Each **scallop**, a run of the trace
   outside the band, counts with its height beyond the band edge; runs shorter than
   2 ft or lower than 0.03 in (0.76 mm) are ignored (CT 526). Scallops are found in each
   segment's part of the trace (one cut by a segment boundary counts in both parts).
4. **PI** = sum of the scallop heights / segment length: in/mi (CT 526's unit) and mm/km
   (= m/m × 1e6; 1 in/mi = 15.78 mm/km).
5. **Must-grind bumps**: CT 526 lays a bump template, a 25 ft line with a 0.3 in
   (7.6 mm) offset, on the trace; a bump is where the trace rises more than 0.3 in above
   the chord of the trace over 25 ft. roadvib reports each run of such samples with its
   start, end and peak chainage and height.

Simplifications (stated, not hidden): the band is centred on the segment mean instead of
being placed by eye; the support bogies are reduced to their ends.

References
----------
.. [1] California Department of Transportation, California Test 526 (2012), Operation of
       California Profilograph and Evaluation of Profiles.
.. [2] ASTM E1274-18, Standard Test Method for Measuring Pavement Roughness Using a
       Profilograph.
.. [3] FHWA ProVAL User's Guide, "Profilograph simulation".
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Final

import numpy as np

from roadvib.errors import AnalysisError, ParameterError
from roadvib.profile import Profile
from roadvib.results import concise_repr, records_frame, table_frame
from roadvib.road._ride_kernels import chord_rise_runs, scallop_sums, smoothed_trace
from roadvib.road.roughness import chord_track

__all__ = [
    "BLANKING_BANDS_M",
    "BUMP_BASE_M",
    "BUMP_HEIGHT_M",
    "PROFILOGRAPH_LENGTH_M",
    "Bump",
    "ProfilographResult",
    "profilograph_pi",
    "profilograph_trace",
]

IN: Final = 0.0254
MI: Final = 1609.344
#: Length of the California profilograph frame, m (25 ft).
PROFILOGRAPH_LENGTH_M: Final = 25 * 12 * IN
#: Blanking bands of CT 526 / ProVAL, m: 0, 0.1 in, 0.2 in.
BLANKING_BANDS_M: Final = (0.0, 0.1 * IN, 0.2 * IN)
#: Spike filter / minimum scallop length, m (2 ft).
SMOOTHING_M: Final = 2 * 12 * IN
#: Minimum scallop height counted, m (0.03 in).
MIN_SCALLOP_M: Final = 0.03 * IN
#: Bump template offset, m (0.3 in) and base, m (25 ft).
BUMP_HEIGHT_M: Final = 0.3 * IN
BUMP_BASE_M: Final = 25 * 12 * IN


def profilograph_trace(
    elevation: np.ndarray | Sequence[float],
    dx: float,
    *,
    length: float = PROFILOGRAPH_LENGTH_M,
    smoothing: float = SMOOTHING_M,
) -> tuple[np.ndarray, np.ndarray]:
    """Simulated California profilograph trace of one track.

    Parameters
    ----------
    elevation
        Elevations, m.
    dx
        Sample interval, m.
    length
        Frame length, m (25 ft).
    smoothing
        Centred moving-average length applied to the trace, m (2 ft; 0 for none); an odd
        number of samples, ``2 round(smoothing / 2 dx) + 1``.

    Returns
    -------
    position_m : numpy.ndarray
        Chainage of the recording wheel, m from the first sample.
    trace_m : numpy.ndarray
        Trace height, m (positive = the pavement above the frame's chord).
    """
    off, trace = _trace(elevation, dx, length, smoothing)
    return (np.arange(trace.size) + off) * dx, trace


def _trace(elevation: np.ndarray | Sequence[float], dx: float, length: float,
           smoothing: float) -> tuple[int, np.ndarray]:
    """Index of the sample under the first trace value, and the trace (m)."""
    y, h = chord_track(
        elevation, dx, length, extra=2, bad_length="must be > 0 m, got {length!r}",
        too_short="the {length:g} m profilograph needs a profile of at least {need} samples "
        "at dx = {dx:g} m, got {n}",
    )
    w = 2 * round(0.5 * smoothing / dx) + 1 if smoothing > 0 else 1  # odd: centred
    if y.size - 2 * h - w + 1 < 1:
        raise AnalysisError(f"the profile is shorter than the profilograph and its {smoothing:g} m smoothing")
    return h + w // 2, smoothed_trace(y, h, w)


@dataclass(frozen=True)
class Bump:
    """A must-grind bump: the trace more than the template offset above its 25 ft chord.

    Attributes
    ----------
    start_m, end_m, peak_m
        Chainages of the first and last sample over the template and of the highest, m.
    height_m
        Peak height above the chord, m.
    """

    start_m: float
    end_m: float
    peak_m: float
    height_m: float

    __repr__ = concise_repr

    def to_dict(self) -> dict[str, float]:
        """JSON-ready dictionary (with ``height_in``)."""
        return {"start_m": self.start_m, "end_m": self.end_m, "peak_m": self.peak_m,
                "height_m": self.height_m, "height_in": self.height_m / IN}

    def to_frame(self) -> Any:
        """:class:`pandas.DataFrame` with one row (the bump)."""
        return records_frame([self.to_dict()])


@dataclass(frozen=True, eq=False)
class ProfilographResult:
    """Profilograph PI per segment for each blanking band, and the must-grind bumps.

    Attributes
    ----------
    track
        Track name.
    start_m, end_m
        Segment chainages, m.
    bands_m
        Blanking-band widths, m.
    pi_m_per_m
        PI per band and segment, m/m (sum of scallop heights / length), shape
        ``(n_bands, n_segments)``.
    bumps
        Must-grind bumps along the whole track.
    trace_m, trace_start_m, dx
        The simulated trace (height m), the chainage of its first value and its
        spacing, m (:attr:`position_m` gives every chainage).
    """

    track: str
    start_m: np.ndarray
    end_m: np.ndarray
    bands_m: tuple[float, ...]
    pi_m_per_m: np.ndarray
    bumps: tuple[Bump, ...]
    trace_m: np.ndarray = field(repr=False)
    trace_start_m: float = 0.0
    dx: float = 0.0

    @property
    def position_m(self) -> np.ndarray:
        """Chainage of every trace value, m."""
        return self.trace_start_m + self.dx * np.arange(self.trace_m.size)

    @property
    def pi_in_per_mi(self) -> np.ndarray:
        """PI in in/mi (CT 526's unit)."""
        return self.pi_m_per_m * (MI / IN)

    @property
    def pi_mm_per_km(self) -> np.ndarray:
        """PI in mm/km."""
        return self.pi_m_per_m * 1e6

    def __repr__(self) -> str:
        return (
            f"ProfilographResult({self.track!r}, {self.start_m.size} segments, bands "
            f"{', '.join(f'{b / IN:g} in' for b in self.bands_m)}, {len(self.bumps)} bumps)"
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (the ``profilograph`` part of ``roadvib iri`` JSON)."""
        return {
            "track": self.track,
            "bands_in": [b / IN for b in self.bands_m],
            "segments": [
                {"start_m": float(a), "end_m": float(b),
                 "pi_in_per_mi": [float(v) for v in self.pi_in_per_mi[:, i]],
                 "pi_mm_per_km": [float(v) for v in self.pi_mm_per_km[:, i]]}
                for i, (a, b) in enumerate(zip(self.start_m, self.end_m, strict=True))
            ],
            "bumps": [b.to_dict() for b in self.bumps],
        }

    def to_frame(self) -> Any:
        """:class:`pandas.DataFrame`, one row per segment, one PI column per band (in/mi)."""
        cols: dict[str, Any] = {"start_m": self.start_m, "end_m": self.end_m}
        for b, row in zip(self.bands_m, self.pi_in_per_mi, strict=True):
            cols[f"pi_{b / IN:.1f}in_in_per_mi"] = row
        return table_frame(cols)


def _bumps(x0: float, trace: np.ndarray, dx: float, base: float, height: float
           ) -> tuple[Bump, ...]:
    h = max(1, round(0.5 * base / dx))
    if trace.size <= 2 * h:
        return ()
    a, b, p, rise = chord_rise_runs(trace, h, height)
    return tuple(
        Bump(x0 + i * dx, x0 + (j - 1) * dx, x0 + k * dx, float(v))
        for i, j, k, v in zip(a.tolist(), b.tolist(), p.tolist(), rise, strict=True)
    )


def _segment_pi(profile: Profile, track: str | int, segment_length: float,
                bands: Sequence[float], length: float, smoothing: float,
                min_scallop_length: float, min_scallop_height: float,
                bounds: tuple[np.ndarray, np.ndarray] | None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, np.ndarray]:
    """The PI part of :func:`profilograph_pi` (same arguments): segment starts and ends (m),
    PI per band and segment (m/m), the chainage of the first trace value (m) and the trace
    (m). No bumps (the ride-quality table needs only the PI)."""
    if not np.isfinite(segment_length) or segment_length <= 0:
        raise ParameterError("segment_length", f"must be > 0 m, got {segment_length!r}")
    for b in bands:
        if not np.isfinite(b) or b < 0:
            raise ParameterError("bands", f"blanking band must be >= 0 m, got {b!r}")
    z = profile.track(track)
    dx, x_first = profile.dx, profile.start
    off, trace = _trace(z, dx, length, smoothing)
    x0 = x_first + off * dx
    total = (z.size - 1) * dx
    if bounds is None:
        n_seg = int(np.ceil(total / segment_length - 1e-9))
        m_idx = np.arange(n_seg)
        start = x_first + m_idx * segment_length
        end = x_first + np.minimum((m_idx + 1) * segment_length, total)
    else:
        start, end = np.asarray(bounds[0], float), np.asarray(bounds[1], float)
    n = trace.size
    lo = np.clip(np.ceil(np.round((start - x0) / dx, 6)), 0, n).astype(np.int64)
    hi = np.clip(np.ceil(np.round((end - x0) / dx, 6)), 0, n).astype(np.int64)
    if end[-1] >= x0 + (n - 1) * dx - 1e-9 * dx:
        hi[-1] = n  # the last segment keeps the trace's last sample
    min_len = int(np.ceil(min_scallop_length / dx - 1e-6))
    sums = scallop_sums(trace, lo, hi,
                        np.asarray(bands, dtype=float), min_len, float(min_scallop_height) - 1e-12)
    return start, end, sums / (end - start), x0, trace


def profilograph_pi(
    profile: Profile,
    *,
    segment_length: float = 0.1 * MI,
    track: str | int = 0,
    bands: Sequence[float] = BLANKING_BANDS_M,
    length: float = PROFILOGRAPH_LENGTH_M,
    smoothing: float = SMOOTHING_M,
    min_scallop_length: float = SMOOTHING_M,
    min_scallop_height: float = MIN_SCALLOP_M,
    bump_height: float = BUMP_HEIGHT_M,
    bump_base: float = BUMP_BASE_M,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
) -> ProfilographResult:
    """Profile Index of a simulated California profilograph per segment (CT 526).

    Parameters
    ----------
    profile
        The profile (elevations, m).
    segment_length
        Segment length, m (0.1 mi = 160.9 m, CT 526's section; 100 m for the IRI table).
    track
        Track to use.
    bands
        Blanking-band widths, m (default 0, 2.54 mm, 5.08 mm).
    length, smoothing
        Frame length and trace smoothing, m (see :func:`profilograph_trace`).
    min_scallop_length, min_scallop_height
        Scallops shorter (m) or lower (m) are not counted (2 ft, 0.03 in).
    bump_height, bump_base
        Bump template offset and base, m (0.3 in over 25 ft).
    bounds
        Segments given by their start and end chainages (m) instead of
        ``segment_length``; a segment the trace does not reach gets NaN.

    Returns
    -------
    ProfilographResult
        PI per band and segment (m/m; in/mi and mm/km properties) and the bumps.
    """
    start, end, pis, x0, trace = _segment_pi(
        profile, track, segment_length, bands, length, smoothing, min_scallop_length,
        min_scallop_height, bounds)
    name = profile.track_names[track] if isinstance(track, int) else str(track)
    dx = profile.dx
    return ProfilographResult(
        track=name,
        start_m=start,
        end_m=end,
        bands_m=tuple(float(b) for b in bands),
        pi_m_per_m=pis,
        bumps=_bumps(x0, trace, dx, bump_base, bump_height),
        trace_m=trace,
        trace_start_m=x0,
        dx=dx,
    )
