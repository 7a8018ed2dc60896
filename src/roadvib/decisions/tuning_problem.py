"""Suspension tuning problem: the criterion and limits of a tuning and their vectorised
evaluation over many parameter sets (the searches are in :mod:`roadvib.decisions.tuning`).

The criterion for a parameter set ``p`` is the weighted RMS acceleration of the seat point,
averaged (in mean square) over roads ``r`` with weights ``w_r`` and speeds ``V`` with
probabilities ``π_V``::

    J(p)² = Σ_r Σ_V w_r π_V a_w²(p; r, V),   a_w² = ∫ |W_k(f)|² |H_a(f, V; p)|² S_r(f; V) df

with ``S_r(f; V) = Gd_r(f/V)/V`` the one-sided temporal road PSD (m²/Hz) and ``H_a`` the
seat acceleration FRF with the wheelbase delays (spectral method of Barbosa 2012, §4–5;
weighting of ISO 2631-1:1997, Annex A, from :mod:`roadvib.standards.iso_2631_1`). The
constraints are, over every road, speed and axle,

    k_σ · σ_travel ≤ travel limit     (e.g. 3σ: exceeded 0.27 % of the time for a Gaussian)
    σ_(tyre force / static load) ≤ tyre load limit      (road holding)

Every evaluation goes through the vectorised FRF kernels (:mod:`roadvib.vehicle.sweep`,
:func:`roadvib.vehicle.kernels.weighted_power`): many parameter sets × frequencies ×
speeds × roads in a few array operations. A :class:`TuningProblem` holds the vehicle,
roads, speeds, variables, bounds and limits; :meth:`TuningProblem.evaluate` gives the
criterion and constraints of ``(P, d)`` parameter sets.

References
----------
.. [1] ISO 2631-1:1997, Annex A (frequency weighting Wk), 8.2 (comfort).
.. [2] Barbosa, R. S. (2012). Vehicle dynamic response due to pavement roughness, §4–5.
.. [3] Newland, D. E. (1993). *An Introduction to Random Vibrations, Spectral and Wavelet
       Analysis*, 3rd ed., ch. 7 and Appendix 1 (mean square response integrals).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from roadvib.errors import AnalysisError, ParameterError
from roadvib.response.comfort import SeatPoint, seat_axes
from roadvib.response.spectral import clipped_trapezoid_weights
from roadvib.results import concise_repr, table_frame
from roadvib.road.input_spectrum import DEFAULT_BAND, RoadSpectrum
from roadvib.standards.iso_2631_1 import weighting_magnitude
from roadvib.vehicle import kernels
from roadvib.vehicle.base import VehicleModel, require_vehicle
from roadvib.vehicle.sweep import batch_output_receptance
from roadvib.vocab import WeightingName

__all__ = [
    "Evaluation",
    "TuningProblem",
    "default_variables",
    "read_bounds_toml",
]

WeightingSpec = WeightingName | Callable[[np.ndarray], np.ndarray]

_TUNABLE = ("suspension_stiffness", "suspension_damping", "seat_stiffness", "seat_damping")
_CHUNK = 256


def default_variables(model: VehicleModel) -> list[str]:
    """Parameters tuned by default: every suspension (and seat, where the model has one)
    stiffness and damping. Tyre stiffness is tuned only when given bounds."""
    return [k for k in model.params.model_dump() if any(t in k for t in _TUNABLE)]


def read_bounds_toml(path: str) -> dict[str, tuple[float, float]]:
    """Read tuning bounds: a TOML file with a ``[bounds]`` table ``name = [low, high]`` (SI).

    Example::

        [bounds]
        front_suspension_damping_n_s_per_m = [300.0, 4000.0]
        front_tyre_stiffness_n_per_m = [120e3, 250e3]
    """
    from pathlib import Path

    from roadvib.errors import InputFileError
    from roadvib.io.toml_file import read_toml

    p = Path(path)
    data = read_toml(p)
    table = data.get("bounds")
    if not isinstance(table, dict) or not table:
        raise InputFileError(p, "needs a [bounds] table of name = [low, high]")
    out = {}
    for k, v in table.items():
        if not (isinstance(v, list) and len(v) == 2 and all(isinstance(x, int | float) for x in v)):
            raise InputFileError(p, f"bounds.{k}: expected [low, high], got {v!r}")
        out[str(k)] = (float(v[0]), float(v[1]))
    return out


@dataclass(frozen=True, eq=False)
class Evaluation:
    """Criterion and constraints of parameter sets ``(P,)``.

    Attributes
    ----------
    objective
        ``J``, the road/speed mean-square average of the weighted RMS seat acceleration, m/s², ``(P,)``.
    comfort
        ``a_w`` per road and speed, m/s², ``(P, R, V)``.
    travel
        Travel measure ``k_σ · max σ_travel`` over roads, speeds and axles, m, ``(P,)``.
    tyre
        ``max σ`` of the dynamic tyre load ratio, 1, ``(P,)``.
    feasible
        Both limits met, ``(P,)``.
    """

    objective: np.ndarray
    comfort: np.ndarray
    travel: np.ndarray
    tyre: np.ndarray
    feasible: np.ndarray

    __repr__ = concise_repr

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary of every parameter set: ``J`` and ``a_w`` per road and speed
        (m/s²), travel (m), tyre load ratio, ``feasible``."""
        return {"objective_m_s2": self.objective.tolist(), "a_w_m_s2": self.comfort.tolist(),
                "travel_m": self.travel.tolist(), "tyre_load_rms": self.tyre.tolist(),
                "feasible": self.feasible.tolist()}

    def to_frame(self) -> Any:
        """:class:`pandas.DataFrame`, one row per parameter set (``a_w`` per road and speed
        stays in :meth:`to_dict`)."""
        return table_frame({"objective_m_s2": self.objective, "travel_m": self.travel,
                            "tyre_load_rms": self.tyre, "feasible": self.feasible})


class TuningProblem:
    """Everything that defines a tuning: vehicle, roads, speeds, variables, bounds, limits.

    Parameters
    ----------
    vehicle
        The vehicle to tune (its parameters are the starting point).
    roads
        One road PSD or a list (:class:`~roadvib.road.input_spectrum.RoadSpectrum`:
        ``RoadSpectrum.iso_class("C")``, ``.power_law``, ``.from_psd``, or a measured
        profile's ``RoadSpectrum.from_profile``).
    speeds_m_s
        Design speeds, m/s.
    road_weights, speed_weights
        Relative weights of roads (e.g. share of traffic) and speeds (a speed distribution);
        normalised to sum 1. Default: equal.
    variables
        Parameter names to tune (default :func:`default_variables`).
    bounds
        ``{name: (low, high)}`` in SI; a name not in ``variables`` is added to them. Default for
        a variable: 0.5–2 × the starting value for stiffness, 0.25–4 × for damping.
    travel_limit_m
        Limit on ``travel_sigma · σ_travel`` of every suspension, m (None: no limit).
    travel_sigma
        Multiple of the RMS travel that must stay within the limit (3 → 99.7 % of the time).
    tyre_load_limit
        Limit on the RMS dynamic tyre load ratio of every tyre (e.g. 0.3; None: no limit).
    seat_x_m
        Seat point forward of the body CG, m (vertical acceleration ``z̈ + x θ̈``).
    weighting
        ``"Wk"`` (default) or another ISO 2631-1 weighting name, or a callable returning
        ``|W(f)|²`` on an array of frequencies in Hz (for special criteria and tests).
    band
        Spatial band of the road, cycles/m (default 0.01–10).
    points_per_decade
        Density of the log-spaced frequency grid.
    """

    def __init__(
        self,
        vehicle: VehicleModel,
        roads: RoadSpectrum | Sequence[RoadSpectrum],
        speeds_m_s: float | Sequence[float] | np.ndarray,
        *,
        road_weights: Sequence[float] | None = None,
        speed_weights: Sequence[float] | None = None,
        variables: Sequence[str] | None = None,
        bounds: Mapping[str, tuple[float, float]] | None = None,
        travel_limit_m: float | None = None,
        travel_sigma: float = 3.0,
        tyre_load_limit: float | None = None,
        seat_x_m: float = 0.0,
        weighting: WeightingSpec = "Wk",
        band: tuple[float, float] = DEFAULT_BAND,
        points_per_decade: int = 100,
    ) -> None:
        self.base = require_vehicle(vehicle)
        road_list = [roads] if isinstance(roads, RoadSpectrum) else list(roads)
        if not road_list:
            raise ParameterError("roads", "need at least one road")
        for r in road_list:
            if not isinstance(r, RoadSpectrum):
                raise ParameterError("roads", "expected RoadSpectrum objects (RoadSpectrum.iso_class, "
                                     f".power_law, .from_psd, .from_profile), got {type(r).__name__}")
        self.roads: list[RoadSpectrum] = road_list
        self.road_weights = _normalise(road_weights, len(self.roads), "road_weights")
        v = np.atleast_1d(np.asarray(speeds_m_s, dtype=float))
        if v.ndim != 1 or v.size == 0 or np.any(~np.isfinite(v)) or np.any(v <= 0):
            raise ParameterError("speeds", "speeds must be finite and > 0 m/s")
        self.speeds_m_s = v
        self.speed_weights = _normalise(speed_weights, v.size, "speed_weights")
        data = self.base.params.model_dump()
        names = list(variables) if variables is not None else default_variables(self.base)
        for k in bounds or {}:
            if k not in names:
                names.append(k)
        for k in names:
            if k not in data:
                raise ParameterError("bounds", f"{k!r} is not a parameter of {self.base.model_type}")
            if not any(t in k for t in (*_TUNABLE, "tyre_stiffness", "tyre_damping")):
                raise ParameterError("bounds", f"{k!r} cannot be tuned (only stiffness and damping)")
        if not names:
            raise ParameterError("variables", f"{self.base.name} has no tunable parameters")
        self.variables: tuple[str, ...] = tuple(names)
        self.start = np.array([float(data[k]) for k in names])
        lo, hi = [], []
        for k, x0 in zip(names, self.start, strict=True):
            if bounds and k in bounds:
                a, b = (float(t) for t in bounds[k])
            else:
                a, b = ((0.5, 2.0) if "stiffness" in k else (0.25, 4.0))
                a, b = a * x0, b * x0
            if not (math.isfinite(a) and math.isfinite(b) and 0 < a < b):
                raise ParameterError(k, f"bounds must satisfy 0 < low < high, got ({a}, {b})")
            lo.append(a)
            hi.append(b)
        self.lower, self.upper = np.array(lo), np.array(hi)
        if travel_limit_m is not None and not travel_limit_m > 0:
            raise ParameterError("travel_limit_m", f"must be > 0 m, got {travel_limit_m!r}")
        if tyre_load_limit is not None and not tyre_load_limit > 0:
            raise ParameterError("tyre_load_limit", f"must be > 0, got {tyre_load_limit!r}")
        if not travel_sigma > 0:
            raise ParameterError("travel_sigma", f"must be > 0, got {travel_sigma!r}")
        self.travel_limit_m = travel_limit_m
        self.travel_sigma = float(travel_sigma)
        self.tyre_load_limit = tyre_load_limit
        self.seat = SeatPoint("seat", float(seat_x_m))
        self.weighting = weighting
        self._setup_grid(band, int(points_per_decade))

    # ------------------------------------------------------------------ internals
    def _setup_grid(self, band: tuple[float, float], ppd: int) -> None:
        model = self.base
        self._seat = seat_axes(model, self.seat)["z"]
        specs = model.output_specs()
        self._travel = [k for k in specs if k.endswith("suspension_travel")]
        self._tyre = [k for k in specs if k.endswith("tyre_load_ratio")]
        self._outs = list(self._seat) + self._travel + self._tyre
        n1, n2 = float(band[0]), float(band[1])
        sup = [r.support for r in self.roads]
        lo_n = np.array([max(n1, s[0]) for s in sup])
        hi_n = np.array([min(n2, s[1]) for s in sup])
        if np.any(lo_n >= hi_n):
            raise AnalysisError("a road PSD does not cover the spatial band")
        v = self.speeds_m_s
        f_lo, f_hi = float(v.min() * lo_n.min()), float(v.max() * hi_n.max())
        npts = max(int(np.ceil(np.log10(f_hi / f_lo) * max(ppd, 20))) + 1, 16)
        f = np.geomspace(f_lo, f_hi, npts)
        R, V = len(self.roads), v.size
        rv_v = np.tile(v, R)  # (R·V,)  road-major
        W = np.empty((R * V, f.size))
        for r, road in enumerate(self.roads):
            wq = clipped_trapezoid_weights(f, v * lo_n[r], v * hi_n[r])
            W[r * V:(r + 1) * V] = wq * road.temporal_psd(f[None, :], v[:, None])
        if callable(self.weighting):
            w2 = np.asarray(self.weighting(f), dtype=float)
            if w2.shape != f.shape:
                raise ParameterError("weighting", "a weighting callable must return |W(f)|² of the shape of f")
        else:
            w2 = weighting_magnitude(f, self.weighting) ** 2
        self.frequency_hz = f
        self._rv_speeds = rv_v
        self._W = W
        self._Wc = W * w2[None, :]

    def model_at(self, values: Sequence[float] | np.ndarray, *, name: str | None = None) -> VehicleModel:
        """The vehicle with the variables set to ``values`` (SI)."""
        changes = {k: float(x) for k, x in zip(self.variables, values, strict=True)}
        m = self.base.with_params(**changes)
        if name is None:
            return m
        return type(m)(m.params, name=name, description=m.description)

    def evaluate(self, values: np.ndarray | Sequence[Sequence[float]]) -> Evaluation:
        """Criterion and constraints for parameter sets ``values`` ``(P, d)`` (or ``(d,)``), SI."""
        X = np.atleast_2d(np.asarray(values, dtype=float))
        if X.shape[1] != len(self.variables):
            raise ParameterError("values", f"expected {len(self.variables)} columns ({', '.join(self.variables)})")
        parts = [self._evaluate_chunk(X[i:i + _CHUNK]) for i in range(0, X.shape[0], _CHUNK)]
        comfort = np.concatenate([p[0] for p in parts])
        travel = np.concatenate([p[1] for p in parts])
        tyre = np.concatenate([p[2] for p in parts])
        wt = (self.road_weights[:, None] * self.speed_weights[None, :])[None]
        objective = np.sqrt(np.sum(wt * comfort**2, axis=(1, 2)))
        feasible = np.ones(X.shape[0], dtype=bool)
        if self.travel_limit_m is not None:
            feasible &= travel <= self.travel_limit_m * (1 + 1e-9)
        if self.tyre_load_limit is not None:
            feasible &= tyre <= self.tyre_load_limit * (1 + 1e-9)
        return Evaluation(objective, comfort, travel, tyre, feasible)

    def _evaluate_chunk(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        models = [self.model_at(row) for row in X]
        f = self.frequency_hz
        w = 2 * np.pi * f
        Y = batch_output_receptance(models, f, self._outs)  # (P, f, o, m)
        offs = np.asarray(self.base.input_offsets_m(), dtype=float)
        groups = np.asarray(self.base.input_tracks(), dtype=int)
        ns = len(self._seat)
        Ys = np.zeros_like(Y[:, :, :1, :])
        for i, c in enumerate(self._seat.values()):
            Ys = Ys + c * Y[:, :, i:i + 1, :]
        ms_seat = kernels.weighted_power(Ys, w, offs, self._rv_speeds, self._Wc, input_groups=groups)
        ms_rest = kernels.weighted_power(Y[:, :, ns:, :], w, offs, self._rv_speeds, self._W, input_groups=groups)
        R, V = len(self.roads), self.speeds_m_s.size
        comfort = np.sqrt(np.maximum(ms_seat[:, 0, :], 0.0)).reshape(-1, R, V)
        rms = np.sqrt(np.maximum(ms_rest, 0.0))  # (P, o', R·V)
        nt = len(self._travel)
        travel = self.travel_sigma * rms[:, :nt].max(axis=(1, 2)) if nt else np.zeros(X.shape[0])
        tyre = rms[:, nt:].max(axis=(1, 2)) if self._tyre else np.zeros(X.shape[0])
        return comfort, travel, tyre

    # normalised log coordinates u in [0, 1]^d
    def to_unit(self, values: np.ndarray) -> np.ndarray:
        """Parameter values (SI) → unit-cube coordinates (log scale within the bounds)."""
        return np.log(np.asarray(values) / self.lower) / np.log(self.upper / self.lower)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Unit-cube coordinates → parameter values (SI)."""
        return self.lower * (self.upper / self.lower) ** np.asarray(u)

    def describe(self) -> dict[str, Any]:
        """JSON-ready description of the problem."""
        return {
            "vehicle": self.base.name,
            "roads": [r.label for r in self.roads],
            "road_weights": self.road_weights.tolist(),
            "speeds_m_s": self.speeds_m_s.tolist(),
            "speed_weights": self.speed_weights.tolist(),
            "variables": list(self.variables),
            "bounds": {k: [float(a), float(b)] for k, a, b in zip(self.variables, self.lower, self.upper, strict=True)},
            "travel_limit_m": self.travel_limit_m,
            "travel_sigma": self.travel_sigma,
            "tyre_load_limit": self.tyre_load_limit,
            "seat_x_m": self.seat.x_m,
            "weighting": self.weighting if isinstance(self.weighting, str) else "custom",
        }


def _normalise(w: Sequence[float] | None, n: int, name: str) -> np.ndarray:
    if w is None:
        return np.full(n, 1.0 / n)
    a = np.asarray(w, dtype=float)
    if a.shape != (n,) or np.any(~np.isfinite(a)) or np.any(a < 0) or a.sum() <= 0:
        raise ParameterError(name, f"need {n} non-negative weights with a positive sum, got {w!r}")
    return a / a.sum()
