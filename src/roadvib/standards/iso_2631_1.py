"""ISO 2631-1:1997 whole-body vibration: frequency weightings, multiplying factors and
the comfort reaction scale (Annex C).

The weightings are the standard's analog filter definitions (ISO 2631-1:1997 Annex A,
restated with the same parameters in ISO 8041 Table 3), a cascade of four factors in the
Laplace variable ``s = i 2π f``::

    band limiting, high pass   Hh(s) = s² / (s² + s ω1/Q1 + ω1²)          Q1 = 1/√2
    band limiting, low pass    Hl(s) = ω2² / (s² + s ω2/Q2 + ω2²)         Q2 = 1/√2
    a-v transition             Ht(s) = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)
    upward step                Hs(s) = (1 + s/(Q5 ω5) + s²/ω5²) / (1 + s/(Q6 ω6) + s²/ω6²) · (ω5/ω6)²

    W(s) = K · Hh · Hl · Ht · Hs,     ωi = 2π fi

A parameter given as infinity drops its term (``f3 = ∞``: no zero; ``f5 = f6 = ∞``: no
upward step). The parameters are those of ISO 8041 Table 3 (= ISO 2631-1 Table A.1) as
printed in the Larson Davis HVM200 reference manual, Table 3.1 ("source: ISO 8041"),
https://www.easymanua.ls/larson-davis/hvm200/manual/686640?p=30 .

Comfort multiplying factors (ISO 2631-1:1997, 8.2.3, seated person, seat surface):
translational x, y, z: 1.0; rotational rx 0.63, ry 0.40, rz 0.20 m/rad.

References
----------
.. [1] ISO 2631-1:1997, Mechanical vibration and shock — Evaluation of human exposure to
   whole-body vibration — Part 1: General requirements. Annex A (weighting definitions),
   Tables 3 and 4 (weighting factors), 8.2 (comfort), Annex C (comfort reactions).
.. [2] ISO 8041:2005, Human response to vibration — Measuring instrumentation, Table 3.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from roadvib.errors import ParameterError
from roadvib.vocab import WeightingName

__all__ = [
    "COMFORT_K_FACTORS",
    "COMFORT_SCALE",
    "WEIGHTINGS",
    "WeightingParams",
    "analog_sections",
    "axis_weight",
    "comfort_class",
    "comfort_classes",
    "vibration_total_value",
    "weighting_analog_ba",
    "weighting_magnitude",
    "weighting_response",
]

INF = math.inf
_SQRT_HALF = 1.0 / math.sqrt(2.0)


@dataclass(frozen=True)
class WeightingParams:
    """Parameters of one ISO 2631-1 / ISO 8041 frequency weighting (Hz, dimensionless Q).

    ``math.inf`` for f3, f5, f6 drops the term (see the module notes).
    """

    name: str
    description: str
    f1: float
    f2: float
    f3: float
    f4: float
    Q4: float
    f5: float = INF
    Q5: float = 1.0
    f6: float = INF
    Q6: float = 1.0
    K: float = 1.0
    Q1: float = _SQRT_HALF
    Q2: float = _SQRT_HALF


WEIGHTINGS: dict[str, WeightingParams] = {
    # ISO 8041 Table 3 / ISO 2631-1 Table A.1
    "Wk": WeightingParams("Wk", "vertical (z) acceleration, seat surface, standing, recumbent",
                          0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": WeightingParams("Wd", "horizontal (x, y) acceleration, seat surface, standing",
                          0.4, 100.0, 2.0, 2.0, 0.63),
    "We": WeightingParams("We", "rotational (rx, ry, rz) acceleration, seat surface",
                          0.4, 100.0, 1.0, 1.0, 0.63),
    "Wc": WeightingParams("Wc", "seat-back x acceleration", 0.4, 100.0, 8.0, 8.0, 0.63),
    "Wj": WeightingParams("Wj", "vertical recumbent, under the head", 0.4, 100.0, INF, INF, 1.0,
                          3.75, 0.91, 5.32, 0.91),
}
"""The weightings by name (ISO 8041 Table 3; Wk, Wd, We are ISO 2631-1's for comfort)."""

COMFORT_K_FACTORS: dict[str, float] = {"x": 1.0, "y": 1.0, "z": 1.0, "rx": 0.63, "ry": 0.40, "rz": 0.20}
"""Multiplying factors for comfort, seated, seat surface (ISO 2631-1:1997, 8.2.3);
translational dimensionless, rotational in m/rad."""

AXIS_WEIGHTING: dict[str, WeightingName] = {"x": "Wd", "y": "Wd", "z": "Wk", "rx": "We", "ry": "We", "rz": "We"}
"""The weighting of each seat-surface axis for comfort (ISO 2631-1:1997, Table 1)."""

COMFORT_SCALE: tuple[tuple[str, float, float], ...] = (
    ("not uncomfortable", 0.0, 0.315),
    ("a little uncomfortable", 0.315, 0.63),
    ("fairly uncomfortable", 0.5, 1.0),
    ("uncomfortable", 0.8, 1.6),
    ("very uncomfortable", 1.25, 2.5),
    ("extremely uncomfortable", 2.0, INF),
)
"""ISO 2631-1:1997 Annex C.2.3 comfort reactions: ``(label, low, high)`` in m/s² of the
(total) weighted RMS acceleration. The bands overlap; see :func:`comfort_class`."""


def _params(name: str) -> WeightingParams:
    try:
        return WEIGHTINGS[name]
    except KeyError:
        raise ParameterError("weighting", f"unknown weighting {name!r}; choose from {', '.join(WEIGHTINGS)}") from None


def analog_sections(p: WeightingParams) -> list[tuple[np.ndarray, np.ndarray]]:
    """The four analog sections as ``(b, a)`` polynomials in s (rad/s), highest power first."""
    w1, w2 = 2 * math.pi * p.f1, 2 * math.pi * p.f2
    secs = [
        (np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / p.Q1, w1 * w1])),
        (np.array([w2 * w2]), np.array([1.0, w2 / p.Q2, w2 * w2])),
    ]
    if math.isfinite(p.f4):
        w4 = 2 * math.pi * p.f4
        # (1 + s/w3) / (1 + s/(Q4 w4) + s²/w4²), multiplied through by w4²
        b = np.array([w4 * w4 / (2 * math.pi * p.f3), w4 * w4]) if math.isfinite(p.f3) else np.array([w4 * w4])
        secs.append((b, np.array([1.0, w4 / p.Q4, w4 * w4])))
    if math.isfinite(p.f5) and math.isfinite(p.f6):
        w5, w6 = 2 * math.pi * p.f5, 2 * math.pi * p.f6
        # (s² + s w5/Q5 + w5²)/w5² / ((s² + s w6/Q6 + w6²)/w6²) · (w5/w6)² = (s² + s w5/Q5 + w5²)/(s² + s w6/Q6 + w6²)
        secs.append((np.array([1.0, w5 / p.Q5, w5 * w5]), np.array([1.0, w6 / p.Q6, w6 * w6])))
    return secs


def weighting_analog_ba(name: WeightingName) -> tuple[np.ndarray, np.ndarray]:
    """Analog transfer function of a weighting as polynomials in s (rad/s).

    Returns
    -------
    b, a
        Numerator and denominator, highest power first (as :func:`scipy.signal.freqs`).
    """
    p = _params(name)
    b, a = np.array([p.K]), np.array([1.0])
    for bs, as_ in analog_sections(p):
        b, a = np.polymul(b, bs), np.polymul(a, as_)
    return b, a


def weighting_response(frequency_hz: np.ndarray | float, name: WeightingName) -> np.ndarray:
    """Complex response ``W(i 2π f)`` of a weighting on any frequency grid (Hz).

    Evaluated section by section (numerically robust from 1 mHz to kHz); ``f = 0`` gives 0.
    """
    p = _params(name)
    f = np.asarray(frequency_hz, dtype=float)
    s = 2j * math.pi * f
    out = np.full(f.shape, p.K, dtype=complex)
    for b, a in analog_sections(p):
        out *= np.polyval(b, s) / np.polyval(a, s)
    return out


def weighting_magnitude(frequency_hz: np.ndarray | float, name: WeightingName) -> np.ndarray:
    """``|W(f)|`` of a weighting (dimensionless) on any frequency grid (Hz).

    Examples
    --------
    >>> round(float(weighting_magnitude(1.0, "Wk")), 3)
    0.482
    """
    return np.abs(weighting_response(frequency_hz, name))


def axis_weight(frequency_hz: np.ndarray | float, axis: str) -> np.ndarray:
    """Weight of one seat-surface axis in the comfort value: ``k_axis · |W_axis(f)|``
    (dimensionless for x, y, z; m/rad for rx, ry, rz) on any frequency grid (Hz).

    The axis's weighting (:data:`AXIS_WEIGHTING`: Wk for z, Wd for x and y, We for the
    rotations) times its comfort multiplying factor (:data:`COMFORT_K_FACTORS`, clause
    8.2.3: z 1.0, ry 0.40, rx 0.63, rz 0.20). The comfort value of a point is then
    ``a_v = sqrt(Σ_axes ∫ axis_weight² G_axis df)`` (:func:`vibration_total_value`), the one
    quantity every comfort figure and Annex C label in roadvib is computed from.

    Examples
    --------
    >>> round(float(axis_weight(1.0, "ry") / axis_weight(1.0, "ry") * 0.4), 2)
    0.4
    """
    if axis not in AXIS_WEIGHTING:
        raise ParameterError("axis", f"unknown seat axis {axis!r}; choose from {', '.join(AXIS_WEIGHTING)}")
    return COMFORT_K_FACTORS[axis] * weighting_magnitude(frequency_hz, AXIS_WEIGHTING[axis])


def vibration_total_value(axis_aw: Mapping[str, float], k: Mapping[str, float] | None = None) -> float:
    """Vibration total value ``a_v = sqrt(Σ k_j² a_wj²)`` (ISO 2631-1:1997, 6.5, eq. 9)
    from the weighted RMS ``a_wj`` of each axis (m/s², rad/s²), in m/s².

    ``k`` defaults to the comfort factors :data:`COMFORT_K_FACTORS` (8.2.3).
    """
    kk = COMFORT_K_FACTORS if k is None else k
    total = 0.0
    for axis, a in axis_aw.items():
        if axis not in kk:
            raise ParameterError("axis", f"no multiplying factor for axis {axis!r}")
        total += (kk[axis] * float(a)) ** 2
    return math.sqrt(total)


def comfort_classes(a_w: float) -> list[str]:
    """Every Annex C label whose band contains ``a_w`` (m/s²): one or two (bands overlap).

    A band includes its lower limit and excludes its upper one ("less than 0.315 m/s²:
    not uncomfortable", so 0.315 is "a little uncomfortable").
    """
    a = _check_aw(a_w)
    return [label for label, lo, hi in COMFORT_SCALE if lo <= a < hi]


_BOUNDARIES = tuple(
    math.sqrt(COMFORT_SCALE[i + 1][1] * COMFORT_SCALE[i][2]) if COMFORT_SCALE[i + 1][1] < COMFORT_SCALE[i][2]
    else COMFORT_SCALE[i][2]
    for i in range(len(COMFORT_SCALE) - 1)
)
"""Single-label boundaries: the geometric mean of each overlap (0.315, 0.561, 0.894, 1.414, 2.236 m/s²)."""


def comfort_class(a_w: float) -> str:
    """One Annex C label for ``a_w`` (m/s²).

    Where two bands overlap, the boundary is the geometric mean of the overlap (the point
    on a log scale equally far inside both bands): 0.315, √(0.5·0.63) = 0.561,
    √(0.8·1.0) = 0.894, √(1.25·1.6) = 1.414, √(2.0·2.5) = 2.236 m/s². A value exactly on
    a boundary takes the higher label. :func:`comfort_classes` gives both labels.

    Examples
    --------
    >>> comfort_class(0.2), comfort_class(0.6), comfort_class(3.0)
    ('not uncomfortable', 'fairly uncomfortable', 'extremely uncomfortable')
    """
    a = _check_aw(a_w)
    i = int(np.searchsorted(_BOUNDARIES, a, side="right"))
    return COMFORT_SCALE[i][0]


def _check_aw(a_w: float) -> float:
    a = float(a_w)
    if not math.isfinite(a) or a < 0:
        raise ParameterError("a_w", f"weighted acceleration must be finite and >= 0 m/s², got {a_w!r}")
    return a
