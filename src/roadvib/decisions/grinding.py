"""Diamond-grinding simulation with machine limits (ProVAL-style smoothness assurance).

:func:`grind` lowers the bumps of a profile the way a diamond grinder does and measures the
road before and after. The cut itself is the ``"grind"`` repair of
:class:`roadvib.decisions.repair.Repair` (one implementation): wherever the profile stands more than
``tolerance_m`` above its moving average over ``reference_m`` (the grinder's frame, 7.62 m =
25 ft by default), the excess is removed, and

- no cut is deeper than ``max_depth_m`` (machine / specification limit);
- the grinding head, ``head_length_m`` long, cannot follow dips shorter than itself: the cut
  surface is the morphological closing of the target surface by a flat head of that length,
  and never above the original road;
- grinding only removes material: the ground profile is never above the original one and
  never more than ``max_depth_m`` below it.

With a ``target`` (every segment's IRI at or below a value) only the failing segments are
ground, each with the largest tolerance that meets the target (found by bisection), i.e.
the least grinding that does it; a segment the depth limit keeps above the target is ground
as deep as allowed and reported as not met.

Defaults and their source
-------------------------
- ``reference_m = 7.62 m`` (25 ft): the grinder reference already used by
  :mod:`roadvib.decisions.repair` (ProVAL's smoothness-assurance grinder reference).
- ``head_length_m = 1.0 m``: the order of the length of a diamond-grinding head assembly
  (brief of issue 14, "about 1 m"); no standard fixes it — give your machine's value.
- ``max_depth_m = 5 mm``: a typical single-pass limit of corrective grinding used as a
  conservative default; specifications differ — give yours.

Indices before/after: IRI per track and segment (:func:`roadvib.road.roughness.iri_segments`).
Further indices (e.g. the profilograph PI) are added to :data:`INDEXES` as
``name -> function(profile, segment_length) -> array (n_tracks, n_segments)``.

References
----------
.. [1] FHWA ProVAL user's guide, "Smoothness Assurance" (grinding simulation).
.. [2] ASTM E1926 (IRI).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from roadvib.decisions.repair import GRINDER_REFERENCE_M, Repair, apply_repairs
from roadvib.errors import ParameterError
from roadvib.profile import Profile
from roadvib.results import records_frame

__all__ = [
    "DEFAULT_HEAD_LENGTH_M",
    "DEFAULT_MAX_DEPTH_M",
    "INDEXES",
    "GrindResult",
    "GrindTarget",
    "grind",
    "parse_grind_target",
]

DEFAULT_MAX_DEPTH_M = 0.005
"""Default deepest cut, m (5 mm)."""
DEFAULT_HEAD_LENGTH_M = 1.0
"""Default grinding-head length, m."""
_BISECTIONS = 14
_CUT_EPS_M = 1e-6  # a sample counts as ground when lowered by more than 1 µm


def _iri_index(profile: Profile, segment_length: float) -> np.ndarray:
    from roadvib.road.roughness import iri_segments

    return iri_segments(profile, segment_length=segment_length).iri_m_per_km


INDEXES: dict[str, Callable[[Profile, float], np.ndarray]] = {"iri_m_per_km": _iri_index}
"""Indices measured before and after grinding, per track and segment."""
_TARGET_INDEX = {"iri": "iri_m_per_km"}  # target kind -> index it limits (add "pi" here)


@dataclass(frozen=True)
class GrindTarget:
    """Target of a grinding plan: every segment's IRI (every track) ``<= value`` m/km."""

    kind: str
    value: float

    @property
    def index(self) -> str:
        """Name of the index in :data:`INDEXES` the target limits."""
        return _TARGET_INDEX[self.kind]

    def __post_init__(self) -> None:
        if self.kind not in _TARGET_INDEX:
            raise ParameterError("target", f"unknown target {self.kind!r} ({', '.join(_TARGET_INDEX)})")
        if not (np.isfinite(self.value) and self.value > 0):
            raise ParameterError("target", f"value must be > 0, got {self.value!r}")

    def __str__(self) -> str:
        return f"iri<={self.value:g} m/km"


def parse_grind_target(text: str) -> GrindTarget:
    """``"iri<=2"`` (m/km, the default unit), ``"iri<=2m/km"`` or ``"iri<=130in/mi"``."""
    m = re.fullmatch(r"\s*(iri)\s*<=?\s*([0-9.eE+-]+)\s*(m/km|mm/m|in/mi)?\s*", str(text))
    if not m:
        raise ParameterError("--target", f"expected iri<=VALUE[m/km|in/mi], got {text!r}")
    try:
        value = float(m.group(2))
    except ValueError:
        raise ParameterError("--target", f"{m.group(2)!r} is not a number") from None
    if m.group(3) == "in/mi":
        from roadvib.units import m_per_km_from_in_per_mi

        value = float(m_per_km_from_in_per_mi(value))
    return GrindTarget(m.group(1), value)


@dataclass(frozen=True, eq=False)
class GrindResult:
    """Result of :func:`grind`.

    Attributes
    ----------
    before, ground
        The profile before and after grinding (elevations in m).
    repairs
        The grinding operations applied (:class:`roadvib.decisions.repair.Repair`, method ``"grind"``).
    start_m, end_m
        Segment chainages, m.
    indexes_before, indexes_after
        Index name (e.g. ``"iri_m_per_km"``) -> values per track and segment.
    overall_iri_before_m_per_km, overall_iri_after_m_per_km
        IRI of each whole track, m/km.
    max_depth_m, head_length_m, reference_m
        Machine limits used, m.
    target
        The target, or ``None``.
    met
        Per segment: the target holds after grinding (all ``True`` without a target).
    """

    before: Profile
    ground: Profile
    repairs: tuple[Repair, ...]
    start_m: np.ndarray
    end_m: np.ndarray
    indexes_before: Mapping[str, np.ndarray]
    indexes_after: Mapping[str, np.ndarray]
    overall_iri_before_m_per_km: np.ndarray
    overall_iri_after_m_per_km: np.ndarray
    max_depth_m: float | None
    head_length_m: float | None
    reference_m: float
    segment_length_m: float
    target: GrindTarget | None = None
    met: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=bool))

    @property
    def depth_m(self) -> np.ndarray:
        """Cut depth per track and sample, m (>= 0)."""
        return self.before.elevation - self.ground.elevation

    @property
    def deepest_cut_m(self) -> float:
        """Deepest cut over all tracks, m."""
        return float(np.max(self.depth_m))

    @property
    def ground_length_m(self) -> np.ndarray:
        """Length ground (cut deeper than 1 µm) per track, m."""
        return np.sum(self.depth_m > _CUT_EPS_M, axis=1) * self.before.dx

    @property
    def removed_area_m2(self) -> np.ndarray:
        """Removed cross-section area along each track, m² (= m³ per m of width)."""
        return np.sum(self.depth_m, axis=1) * self.before.dx

    def __repr__(self) -> str:
        a = float(np.mean(self.overall_iri_before_m_per_km))
        b = float(np.mean(self.overall_iri_after_m_per_km))
        return (f"GrindResult({len(self.repairs)} grind(s), IRI {a:.3f} -> {b:.3f} m/km, "
                f"deepest cut {self.deepest_cut_m * 1e3:.2f} mm)")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (SI units; see docs/ride-quality-compare.md)."""
        names = self.before.track_names
        tracks = []
        for i, name in enumerate(names):
            segs = []
            for j in range(self.start_m.size):
                row: dict[str, Any] = {"start_m": float(self.start_m[j]), "end_m": float(self.end_m[j])}
                for key in self.indexes_before:
                    row[f"{key}_before"] = float(self.indexes_before[key][i, j])
                    row[f"{key}_after"] = float(self.indexes_after[key][i, j])
                row["met"] = bool(self.met[j])
                segs.append(row)
            tracks.append({
                "name": name,
                "iri_before_m_per_km": float(self.overall_iri_before_m_per_km[i]),
                "iri_after_m_per_km": float(self.overall_iri_after_m_per_km[i]),
                "deepest_cut_m": float(np.max(self.depth_m[i])),
                "ground_length_m": float(self.ground_length_m[i]),
                "removed_area_m2": float(self.removed_area_m2[i]),
                "segments": segs,
            })
        return {
            "max_depth_m": self.max_depth_m,
            "head_length_m": self.head_length_m,
            "reference_m": self.reference_m,
            "segment_length_m": self.segment_length_m,
            "target": None if self.target is None else {"kind": self.target.kind,
                                                        "value": self.target.value},
            "target_met": bool(np.all(self.met)),
            "repairs": [r.to_dict() for r in self.repairs],
            "tracks": tracks,
        }

    def to_frame(self) -> Any:
        """One row per track and segment (pandas DataFrame)."""
        return records_frame([{"track": tr["name"], **s} for tr in self.to_dict()["tracks"]
                              for s in tr["segments"]])


def _segment_bounds(profile: Profile, segment_length: float) -> tuple[np.ndarray, np.ndarray]:
    from roadvib.road.roughness import iri_segments_array

    _, a, b, _ = iri_segments_array(profile.elevation[0], profile.dx, segment_length=segment_length)
    return profile.start + a, profile.start + b


def grind(
    profile: Profile,
    *,
    max_depth_m: float | None = DEFAULT_MAX_DEPTH_M,
    head_length_m: float | None = DEFAULT_HEAD_LENGTH_M,
    reference_m: float = GRINDER_REFERENCE_M,
    tolerance_m: float = 0.0,
    target: GrindTarget | str | None = None,
    sections: Sequence[tuple[float, float]] | None = None,
    segment_length_m: float = 100.0,
) -> GrindResult:
    """Simulate diamond grinding of a profile within machine limits.

    Parameters
    ----------
    profile
        The road (every track is ground), elevations in m.
    max_depth_m
        Deepest cut, m (default 5 mm; ``None`` = unlimited).
    head_length_m
        Grinding-head length, m (default 1 m; ``None`` = a point head).
    reference_m
        Length of the grinder's moving-average reference, m (default 7.62 m = 25 ft).
    tolerance_m
        Height above the reference left in place, m (without a target).
    target
        ``GrindTarget`` or text such as ``"iri<=2"`` (m/km): grind only the segments above
        it, each just enough (largest tolerance that meets it). ``None``: grind ``sections``
        (default the whole profile) with ``tolerance_m``.
    sections
        ``(start, end)`` chainages to grind, m (without a target).
    segment_length_m
        Segment length of the before/after indices, m.

    Returns
    -------
    GrindResult
        The ground profile, the repairs, IRI per segment before and after, cut statistics.

    Examples
    --------
    >>> import numpy as np
    >>> from roadvib.profile import Profile
    >>> z = np.zeros(2001); z[1000:1004] = 0.004          # a 4 mm, 0.1 m long bump
    >>> r = grind(Profile.from_arrays(z, 0.025), head_length_m=None)
    >>> round(r.deepest_cut_m * 1e3, 3)                     # ground to its reference
    3.948
    """
    if not (np.isfinite(tolerance_m) and tolerance_m >= 0):
        raise ParameterError("tolerance_m", f"must be >= 0 m, got {tolerance_m!r}")
    if not (np.isfinite(reference_m) and reference_m > 0):
        raise ParameterError("reference_m", f"must be > 0 m, got {reference_m!r}")
    if isinstance(target, str):
        target = parse_grind_target(target)
    x0, x1 = profile.start, profile.end
    base = Repair(x0, x1, method="grind", reference_m=reference_m, tolerance_m=tolerance_m,
                  max_depth_m=max_depth_m, head_length_m=head_length_m,
                  taper_m=head_length_m if head_length_m is not None else profile.dx)
    starts, ends = _segment_bounds(profile, segment_length_m)
    before = {k: f(profile, segment_length_m) for k, f in INDEXES.items()}
    repairs: list[Repair] = []
    if target is None:
        for a, b in sections if sections is not None else [(x0, x1)]:
            if not (x0 <= a < b <= x1 + 1e-9):
                raise ParameterError("sections", f"{a}-{b} m is not inside {x0:g}-{x1:g} m")
            repairs.append(_with(base, a, b, tolerance_m))
        ground = apply_repairs(profile, repairs)
    else:
        ground = profile
        for j in np.flatnonzero(np.max(before[target.index], axis=0) > target.value):
            rep = _least_grind(ground, base, starts, ends, int(j), target, segment_length_m)
            repairs.append(rep)
            ground = _apply_local(ground, rep)
    after = {k: f(ground, segment_length_m) for k, f in INDEXES.items()}
    met = (np.max(after[target.index], axis=0) <= target.value + 1e-12 if target is not None
           else np.ones(starts.size, dtype=bool))
    from roadvib.road.roughness import iri

    return GrindResult(
        before=profile, ground=ground, repairs=tuple(repairs), start_m=starts, end_m=ends,
        indexes_before=MappingProxyType(before), indexes_after=MappingProxyType(after),
        overall_iri_before_m_per_km=np.array([iri(z, profile.dx) for z in profile.elevation]),
        overall_iri_after_m_per_km=np.array([iri(z, ground.dx) for z in ground.elevation]),
        max_depth_m=max_depth_m, head_length_m=head_length_m, reference_m=reference_m,
        segment_length_m=segment_length_m, target=target, met=met,
    )


def _with(base: Repair, a: float, b: float, tol: float) -> Repair:
    from dataclasses import replace

    return replace(base, start_m=float(a), end_m=float(b), tolerance_m=float(tol))


def _warm_length_m() -> float:
    """Distance after which the IRI filter has forgotten its state (< 1e-18), with margin."""
    from roadvib.standards import astm_e1926 as e1926

    a, _ = e1926.golden_car_state_space()
    rate = -float(np.max(np.linalg.eigvals(a).real)) / e1926.SPEED_M_S  # decay per metre
    return 1.5 * float(np.log(1e18)) / rate


def _sub(profile: Profile, lo_m: float, hi_m: float) -> tuple[Profile, int]:
    """The samples of ``profile`` within ``[lo_m, hi_m]`` (m) and the index of the first."""
    i0 = max(0, int(np.floor((lo_m - profile.start) / profile.dx + 1e-9)))
    i1 = min(profile.n_samples, int(np.ceil((hi_m - profile.start) / profile.dx - 1e-9)) + 1)
    return profile.with_elevation(profile.elevation[:, i0:i1], start=profile.start + i0 * profile.dx), i0


def _context_m(rep: Repair, dx: float) -> float:
    """Road needed each side of a grind for its moving average and head, m."""
    return 0.5 * rep.reference_m + (rep.head_length_m or 0.0) + 4 * dx


def _apply_local(profile: Profile, rep: Repair) -> Profile:
    """``rep.apply(profile)`` computed on the section and its context only (same result)."""
    c = _context_m(rep, profile.dx)
    sub, i0 = _sub(profile, rep.start_m - c, rep.end_m + c)
    z = np.array(profile.elevation)
    z[:, i0:i0 + sub.n_samples] = rep.apply(sub).elevation
    return profile.with_elevation(z)


def _least_grind(profile: Profile, base: Repair, starts: np.ndarray, ends: np.ndarray, j: int,
                 target: GrindTarget, segment_length: float) -> Repair:
    """The grind of segment ``j`` with the largest tolerance that brings its index (every
    track) to the target; tolerance 0 (deepest allowed) if none does.

    The bisection works on a window (the segment, its grinding context, and enough road
    before it for the IRI filter to forget its state); the choice is then checked on the
    whole profile and tightened if the window's edge rounding put it just over the target.
    """
    a, b = float(starts[j]), float(ends[j])
    index = INDEXES[target.index]
    j0 = max(0, j - int(np.ceil(_warm_length_m() / segment_length)))
    win, _ = _sub(profile, float(starts[j0]), b + _context_m(base, profile.dx))

    def worst(tol: float, road: Profile, jj: int) -> float:
        g = _apply_local(road, _with(base, a, b, tol))
        return float(np.max(index(g, segment_length)[:, jj]))

    lo = 0.0
    if worst(lo, win, j - j0) > target.value:
        return _with(base, a, b, lo)
    sel = (profile.distance >= a) & (profile.distance <= b)
    hi = float(np.max(np.ptp(profile.elevation[:, sel], axis=1)))  # no cut at this tolerance
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        if worst(mid, win, j - j0) <= target.value:
            lo = mid
        else:
            hi = mid
    for _ in range(8):  # confirm on the whole profile
        if lo == 0.0 or worst(lo, profile, j) <= target.value:
            break
        lo *= 0.9
    return _with(base, a, b, lo)
