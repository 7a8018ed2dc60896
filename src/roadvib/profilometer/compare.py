"""Profile comparison and profiler certification by cross-correlation (Karamihas; AASHTO R 56).

Two measurements of the same road are compared after both are passed through the IRI
filter (the signed golden-car output :func:`roadvib.road.roughness.iri_filtered_slope`), so the
comparison weighs each wavelength as the IRI does. For every distance offset (lag) within
``±max_offset_m`` the agreement is

    ρ(δ) = Σ p q / sqrt(Σ p² Σ q²) × σ_min / σ_max = Σ p q / max(Σ p², Σ q²),

over the overlap of the two filtered series: the correlation coefficient multiplied by the
ratio of the smaller to the larger standard deviation (Karamihas' rating, which penalises a
gain difference that the plain correlation ignores). The offset at the peak aligns the runs
(refined below a sample by a parabola through the peak); ρ there is their agreement.

- **Repeatability** of repeated runs: the mean ρ over all pairs of runs.
- **Accuracy**: the mean ρ of each run against a reference run.
- **Pass/fail** (AASHTO R 56, IRI filter): repeatability >= 0.92, accuracy >= 0.90
  (:data:`R56_REPEATABILITY_MIN`, :data:`R56_ACCURACY_MIN`).

The cross products for all lags come from one FFT correlation
(:func:`scipy.signal.correlate`), the overlap energies from cumulative sums, so two 1 km
runs at 25 mm compare in milliseconds (``benchmarks/compare.py``).

Choices where the public description is incomplete (documented in
docs/ride-quality-compare.md): the filtered series are not mean-removed (the IRI filter has
no DC gain); the overlap must cover at least ``min_overlap`` (default 0.5) of the shorter
run; the default search is ±15 m about the chainages as given.

References
----------
.. [1] Karamihas, S. M., Gillespie, T. D. (2002), Development of Cross Correlation for
       Objective Comparison of Profiles, UMTRI report for FHWA Western Federal Lands.
.. [2] Karamihas, S. M. (2005), Critical Profiler Accuracy Requirements, UMTRI-2005-24.
.. [3] AASHTO R 56-14, Standard Practice for Certification of Inertial Profiling Systems
       (cross-correlation after the IRI filter; repeatability 0.92, accuracy 0.90).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.signal

from roadvib.errors import AnalysisError, ParameterError
from roadvib.profile import Profile
from roadvib.results import records_frame, table_frame

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "R56_ACCURACY_MIN",
    "R56_REPEATABILITY_MIN",
    "CrossCorrelation",
    "ProfileComparison",
    "compare_runs",
    "cross_correlate",
    "filtered_run",
]

R56_REPEATABILITY_MIN = 0.92
"""AASHTO R 56 minimum repeatability (mean pairwise cross-correlation, IRI filter)."""
R56_ACCURACY_MIN = 0.90
"""AASHTO R 56 minimum accuracy (mean cross-correlation against the reference)."""
DEFAULT_MAX_OFFSET_M = 15.0
"""Default half-width of the offset search, m."""


def filtered_run(profile: Profile, track: str | int = 0) -> tuple[np.ndarray, np.ndarray]:
    """IRI-filtered slope of one track and the chainage of each value.

    Returns
    -------
    chainage_m : numpy.ndarray
        Chainage of each filtered value, m (slope ``j`` at ``start + (j + k/2) dx``).
    slope : numpy.ndarray
        Signed golden-car output ``z_s - z_u``, m/m.
    """
    from roadvib.road.roughness import iri_filtered_slope

    z = profile.track(track)
    f = iri_filtered_slope(z, profile.dx)
    k = z.size - f.size
    return profile.start + (np.arange(f.size) + 0.5 * k) * profile.dx, f


@dataclass(frozen=True, eq=False)
class CrossCorrelation:
    """Agreement of two IRI-filtered runs (result of :func:`cross_correlate`).

    Attributes
    ----------
    correlation
        Karamihas' rating ρ at the best offset (1 = identical), dimensionless.
    pearson
        Plain correlation coefficient at that offset.
    gain
        ``σ_run / σ_reference`` over the overlap at that offset.
    offset_m
        Chainage of a feature in the run minus its chainage in the reference, m (sub-sample).
    overlap_m
        Compared length at that offset, m.
    offsets_m, curve
        The searched offsets (m) and ρ at each.
    """

    correlation: float
    pearson: float
    gain: float
    offset_m: float
    overlap_m: float
    offsets_m: np.ndarray = field(repr=False)
    curve: np.ndarray = field(repr=False)

    def __repr__(self) -> str:
        return (f"CrossCorrelation(correlation={self.correlation:.4f}, "
                f"offset_m={self.offset_m:.3f}, gain={self.gain:.3f})")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (no curve)."""
        return {"correlation": self.correlation, "pearson": self.pearson, "gain": self.gain,
                "offset_m": self.offset_m, "overlap_m": self.overlap_m}

    def to_frame(self) -> Any:
        """The correlation curve: columns ``offset_m``, ``correlation`` (pandas DataFrame)."""
        return table_frame({"offset_m": self.offsets_m, "correlation": self.curve})


def _xcorr(p: np.ndarray, q: np.ndarray, dx: float, shift0_m: float, max_offset_m: float,
           min_overlap: float) -> CrossCorrelation:
    """ρ over lags of ``q`` against ``p`` (same spacing); ``shift0_m`` = q.start − p.start."""
    n_p, n_q = p.size, q.size
    num = scipy.signal.correlate(q, p, mode="full", method="fft")
    lags = scipy.signal.correlation_lags(n_q, n_p, mode="full")
    # overlap at lag l: p[i] with q[i + l] for i in [max(0, -l), min(n_p, n_q - l))
    i0 = np.maximum(0, -lags)
    i1 = np.minimum(n_p, n_q - lags)
    cp = np.concatenate(([0.0], np.cumsum(p * p)))
    cq = np.concatenate(([0.0], np.cumsum(q * q)))
    ep = cp[i1] - cp[i0]
    eq = cq[i1 + lags] - cq[i0 + lags]
    count = i1 - i0
    offsets = shift0_m + lags * dx
    keep = (np.abs(offsets) <= max_offset_m + 1e-9 * dx) & (count >= min_overlap * min(n_p, n_q))
    if not np.any(keep):
        raise AnalysisError(
            f"no offset within ±{max_offset_m:g} m overlaps {min_overlap:.0%} of the shorter run "
            f"(the runs start {shift0_m:+.3f} m apart); raise max_offset_m (--max-offset)")
    num, ep, eq, count, offsets = num[keep], ep[keep], eq[keep], count[keep], offsets[keep]
    big = np.maximum(ep, eq)
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = np.clip(np.where(big > 0, num / big, 0.0), -1.0, 1.0)
        pear = np.clip(np.where(ep * eq > 0, num / np.sqrt(ep * eq), 0.0), -1.0, 1.0)
    b = int(np.argmax(rho))
    frac = 0.0
    if 0 < b < rho.size - 1:
        y0, y1, y2 = rho[b - 1], rho[b], rho[b + 1]
        den = y0 - 2 * y1 + y2
        if den < 0:
            frac = float(np.clip(0.5 * (y0 - y2) / den, -0.5, 0.5))
    if ep[b] <= 0:
        raise AnalysisError("the reference run's IRI-filtered profile is zero (a perfectly smooth road)")
    return CrossCorrelation(
        correlation=float(rho[b]), pearson=float(pear[b]), gain=float(np.sqrt(eq[b] / ep[b])),
        offset_m=float(offsets[b] + frac * dx), overlap_m=float(count[b] * dx),
        offsets_m=offsets, curve=rho,
    )


def _same_dx(profiles: Sequence[Profile], names: Sequence[str]) -> float:
    dxs = [p.dx for p in profiles]
    if any(abs(d - dxs[0]) > 1e-9 * dxs[0] for d in dxs):
        listing = ", ".join(f"{n}: {d:g} m" for n, d in zip(names, dxs, strict=True))
        raise ParameterError("runs", f"sample spacings differ ({listing}); resample them to one "
                             "spacing first (Profile.resample, or --resample 0.025m)")
    return float(dxs[0])


def cross_correlate(
    reference: Profile,
    run: Profile,
    *,
    track: str | int = 0,
    max_offset_m: float = DEFAULT_MAX_OFFSET_M,
    min_overlap: float = 0.5,
) -> CrossCorrelation:
    """Cross-correlation of the IRI-filtered profiles of two runs, aligned automatically.

    Parameters
    ----------
    reference, run
        The two measurements (same sample spacing), elevations in m.
    track
        Track compared (name or index), the same in both.
    max_offset_m
        Offsets searched: ``±max_offset_m`` about the chainages as given, m.
    min_overlap
        Least compared length as a fraction of the shorter run.

    Returns
    -------
    CrossCorrelation
        Rating ρ, offset (m), gain and the ρ curve over offsets.

    Examples
    --------
    >>> from roadvib.profile.generate import iso8608_profile
    >>> p = iso8608_profile(300.0, 0.05, iso_class="B", seed=1)
    >>> round(cross_correlate(p, p).correlation, 12)
    1.0
    """
    if not (np.isfinite(max_offset_m) and max_offset_m >= 0):
        raise ParameterError("max_offset_m", f"must be >= 0 m, got {max_offset_m!r}")
    if not 0 < min_overlap <= 1:
        raise ParameterError("min_overlap", f"must be in (0, 1], got {min_overlap!r}")
    dx = _same_dx([reference, run], [reference.name or "reference", run.name or "run"])
    xp, p = filtered_run(reference, track)
    xq, q = filtered_run(run, track)
    return _xcorr(p, q, dx, float(xq[0] - xp[0]), float(max_offset_m), float(min_overlap))


@dataclass(frozen=True, eq=False)
class ProfileComparison:
    """Repeatability and accuracy of repeated runs (result of :func:`compare_runs`).

    Attributes
    ----------
    names
        Run names.
    track
        Track compared.
    pairwise
        ρ of every pair of runs, symmetric ``(n, n)`` with 1 on the diagonal.
    pair_offsets_m
        Offset of run ``j`` against run ``i`` at ``[i, j]``, m.
    pair_gains
        ``σ_j / σ_i`` of the filtered runs at ``[i, j]`` (1 on the diagonal).
    repeatability
        Mean ρ over all pairs (``None`` with a single run).
    accuracy_runs, accuracy_offsets_m, accuracy_gains
        ρ, offset (m) and gain ``σ_run / σ_reference`` of each run against the reference
        (``None`` without one).
    accuracy
        Mean of ``accuracy_runs`` (``None`` without a reference).
    iri_m_per_km, reference_iri_m_per_km
        IRI of each run and of the reference (whole track), m/km.
    repeatability_min, accuracy_min
        Pass thresholds (AASHTO R 56 by default).
    dx
        Sample spacing, m.
    """

    names: tuple[str, ...]
    track: str
    pairwise: np.ndarray
    pair_offsets_m: np.ndarray
    pair_gains: np.ndarray
    repeatability: float | None
    accuracy_runs: np.ndarray | None
    accuracy_offsets_m: np.ndarray | None
    accuracy_gains: np.ndarray | None
    accuracy: float | None
    iri_m_per_km: np.ndarray
    reference_name: str | None
    reference_iri_m_per_km: float | None
    repeatability_min: float
    accuracy_min: float
    dx: float
    chainage_m: tuple[np.ndarray, ...] = field(repr=False, default=())
    filtered: tuple[np.ndarray, ...] = field(repr=False, default=())

    @property
    def repeatability_passed(self) -> bool | None:
        """Repeatability at or above its threshold (``None`` with one run)."""
        return None if self.repeatability is None else bool(self.repeatability >= self.repeatability_min)

    @property
    def accuracy_passed(self) -> bool | None:
        """Accuracy at or above its threshold (``None`` without a reference)."""
        return None if self.accuracy is None else bool(self.accuracy >= self.accuracy_min)

    @property
    def passed(self) -> bool:
        """Every criterion evaluated passed."""
        return all(v is not False for v in (self.repeatability_passed, self.accuracy_passed))

    def __repr__(self) -> str:
        parts = [f"{len(self.names)} runs"]
        if self.repeatability is not None:
            parts.append(f"repeatability={self.repeatability:.3f}")
        if self.accuracy is not None:
            parts.append(f"accuracy={self.accuracy:.3f}")
        parts.append("passed" if self.passed else "FAILED")
        return f"ProfileComparison({', '.join(parts)})"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (see docs/ride-quality-compare.md)."""
        runs = []
        for i, n in enumerate(self.names):
            row: dict[str, Any] = {"name": n, "iri_m_per_km": float(self.iri_m_per_km[i])}
            if (self.accuracy_runs is not None and self.accuracy_offsets_m is not None
                    and self.accuracy_gains is not None):
                row["accuracy"] = float(self.accuracy_runs[i])
                row["offset_to_reference_m"] = float(self.accuracy_offsets_m[i])
                row["gain_to_reference"] = float(self.accuracy_gains[i])
            runs.append(row)
        pairs = [{"a": self.names[i], "b": self.names[j], "correlation": float(self.pairwise[i, j]),
                  "offset_m": float(self.pair_offsets_m[i, j]), "gain": float(self.pair_gains[i, j])}
                 for i, j in itertools.combinations(range(len(self.names)), 2)]
        return {
            "method": "cross-correlation of IRI-filtered profiles (Karamihas; AASHTO R 56)",
            "track": self.track, "dx_m": self.dx, "runs": runs, "pairs": pairs,
            "repeatability": self.repeatability, "repeatability_min": self.repeatability_min,
            "repeatability_passed": self.repeatability_passed,
            "reference": None if self.reference_name is None else {
                "name": self.reference_name, "iri_m_per_km": self.reference_iri_m_per_km},
            "accuracy": self.accuracy, "accuracy_min": self.accuracy_min,
            "accuracy_passed": self.accuracy_passed, "passed": self.passed,
        }

    def to_frame(self) -> Any:
        """One row per run (pandas DataFrame)."""
        return records_frame(self.to_dict()["runs"])

    def plot(self, ax: Axes | None = None) -> Any:
        """Figure of the aligned IRI-filtered runs (:func:`roadvib.plot.compare.plot_comparison`)."""
        from roadvib.plot.compare import plot_comparison

        return plot_comparison(self, ax=ax)


def compare_runs(
    runs: Sequence[Profile],
    reference: Profile | None = None,
    *,
    track: str | int = 0,
    max_offset_m: float = DEFAULT_MAX_OFFSET_M,
    min_overlap: float = 0.5,
    repeatability_min: float = R56_REPEATABILITY_MIN,
    accuracy_min: float = R56_ACCURACY_MIN,
) -> ProfileComparison:
    """Repeatability of repeated runs and accuracy against a reference (AASHTO R 56 style).

    Parameters
    ----------
    runs
        Repeated measurements of one section (same sample spacing), elevations in m.
    reference
        Reference measurement (e.g. a reference profiler); accuracy is skipped without it.
    track
        Track compared (name or index).
    max_offset_m, min_overlap
        Offset search, as in :func:`cross_correlate`.
    repeatability_min, accuracy_min
        Pass thresholds (AASHTO R 56: 0.92 and 0.90).

    Returns
    -------
    ProfileComparison
        Pairwise ρ and offsets, repeatability, accuracy, pass/fail, IRI of each run.
    """
    from roadvib.road.roughness import iri

    runs = list(runs)
    if len(runs) + (reference is not None) < 2:
        raise ParameterError("runs", "need two runs, or one run and a reference")
    names = [p.name or f"run {i + 1}" for i, p in enumerate(runs)]
    if len(set(names)) != len(names):
        names = [f"{n} ({i + 1})" for i, n in enumerate(names)]
    dx = _same_dx(runs + ([reference] if reference is not None else []),
                  names + ([reference.name or "reference"] if reference is not None else []))
    series = [filtered_run(p, track) for p in runs]
    n = len(runs)
    pair = np.eye(n)
    offs = np.zeros((n, n))
    gains = np.ones((n, n))
    for i, j in itertools.combinations(range(n), 2):
        c = _xcorr(series[i][1], series[j][1], dx, float(series[j][0][0] - series[i][0][0]),
                   max_offset_m, min_overlap)
        pair[i, j] = pair[j, i] = c.correlation
        offs[i, j], offs[j, i] = c.offset_m, -c.offset_m
        gains[i, j], gains[j, i] = c.gain, 1.0 / c.gain if c.gain > 0 else np.inf
    rep = float(np.mean(pair[np.triu_indices(n, 1)])) if n >= 2 else None
    acc_runs = acc_offs = acc_gains = None
    acc = ref_iri = None
    if reference is not None:
        xr, fr = filtered_run(reference, track)
        cs = [_xcorr(fr, f, dx, float(x[0] - xr[0]), max_offset_m, min_overlap) for x, f in series]
        acc_runs = np.array([c.correlation for c in cs])
        acc_offs = np.array([c.offset_m for c in cs])
        acc_gains = np.array([c.gain for c in cs])
        acc = float(np.mean(acc_runs))
        ref_iri = iri(reference.track(track), dx)
    first = runs[0]
    tname = first.track_names[first.track_index(track)]
    return ProfileComparison(
        names=tuple(names), track=tname, pairwise=pair, pair_offsets_m=offs, pair_gains=gains,
        repeatability=rep, accuracy_runs=acc_runs, accuracy_offsets_m=acc_offs,
        accuracy_gains=acc_gains, accuracy=acc,
        iri_m_per_km=np.array([iri(p.track(track), dx) for p in runs]),
        reference_name=None if reference is None else (reference.name or "reference"),
        reference_iri_m_per_km=ref_iri, repeatability_min=float(repeatability_min),
        accuracy_min=float(accuracy_min), dx=dx,
        chainage_m=tuple(x for x, _ in series) + ((xr,) if reference is not None else ()),
        filtered=tuple(f for _, f in series) + ((fr,) if reference is not None else ()),
    )
