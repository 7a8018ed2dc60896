"""Chord profilometers: transfer function, zeros and forward model.

A chord (inertia-free, "moving reference") profilometer is a rigid frame riding on
reference wheels at offsets ``a_i`` (m, along the road, relative to the measuring
wheel). The measuring wheel's transducer (an LVDT in the paper) reads its height
relative to the weighted reference line of the other wheels:

    m(x) = y(x) - Σ_i λ_i y(x + a_i),

with ``Σ λ_i = 1`` and ``Σ λ_i a_i = 0`` (a straight road, whatever its height and
grade, reads zero). For ``y = exp(i p x)``, ``p = 2π/wavelength`` (rad/m):

    H(p) = 1 - Σ_i λ_i exp(i a_i p).

For the three-wheel middle chord with outer wheels at ``a1 < 0 < a2`` the weights are
``λ = [a2/(a2-a1), -a1/(a2-a1)]`` (linear interpolation of the chord); a symmetric
chord ``±a`` gives ``H = 1 - cos(a p)``, i.e. ``|H| = 2 sin²(π a/λ)`` with double zeros
at ``λ = a/k``. Every chord has a double zero at infinite wavelength (offset and grade
are not seen); near it ``|H| ≈ (p²/2) |Σ λ_i a_i²|``, so a wave of length λ needs a gain
of about ``λ² / (2π² Σ λ_i a_i²)`` to be recovered.

This module holds the device (:class:`ChordDevice`) and the forward model
(:func:`chord_readings` on arrays, :func:`measure` on a :class:`~roadvib.profile.base.Profile`).
The inverse is in :mod:`roadvib.profilometer.reconstruct`.

References
----------
.. [1] Barbosa, R. S. (2012), §3, eqs. 15–16, as corrected in ``docs/method.md`` §7
       (the printed eq. 15 misses the imaginary unit and the ``1 -`` term).
.. [2] Aknin, P. (1995), cited by [1] for the chord transfer function.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from roadvib.errors import ParameterError
from roadvib.profile import Profile
from roadvib.vocab import ZeroSearch

__all__ = ["ChordDevice", "chord_readings", "measure", "parse_chord"]

_WEIGHT_TOL = 1e-9
#: Resolution (m) to which wheel offsets are taken as rational numbers when looking for
#: their common divisors (analytic zeros).
OFFSET_RESOLUTION = 1e-6


@dataclass(frozen=True)
class ChordDevice:
    """A chord profilometer: reference wheels at ``offsets`` (m) with ``weights``.

    Build it with :meth:`symmetric`, :meth:`three_wheel` or :meth:`from_offsets`.

    Attributes
    ----------
    offsets
        Offsets ``a_i`` of the reference wheels from the measuring wheel, m (non-zero,
        distinct, increasing).
    weights
        Weights ``λ_i`` of the reference line (dimensionless), ``Σ λ_i = 1`` and
        ``Σ λ_i a_i = 0``.
    """

    offsets: tuple[float, ...]
    weights: tuple[float, ...]

    def __post_init__(self) -> None:
        a = np.asarray(self.offsets, dtype=float)
        w = np.asarray(self.weights, dtype=float)
        if a.ndim != 1 or a.size < 2:
            raise ParameterError("chord", f"needs at least two reference wheels, got {a.size}")
        if w.shape != a.shape:
            raise ParameterError("weights", f"{w.size} weights for {a.size} wheel offsets")
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(w))):
            raise ParameterError("chord", "offsets and weights must be finite")
        if np.any(a == 0):
            raise ParameterError("chord", "a reference wheel cannot sit at the measuring wheel (offset 0)")
        order = np.argsort(a)
        a, w = a[order], w[order]
        if np.any(np.diff(a) == 0):
            raise ParameterError("chord", f"duplicate wheel offsets {tuple(a)}")
        span = float(a.max() - a.min())
        if abs(w.sum() - 1.0) > _WEIGHT_TOL:
            raise ParameterError("weights", f"must sum to 1 (a level road reads 0), sum is {w.sum():.12g}")
        if abs(float(w @ a)) > _WEIGHT_TOL * max(span, 1.0):
            raise ParameterError(
                "weights", f"Σ λ_i a_i must be 0 (a graded road reads 0), got {float(w @ a):.6g} m"
            )
        object.__setattr__(self, "offsets", tuple(float(v) for v in a))
        object.__setattr__(self, "weights", tuple(float(v) for v in w))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def symmetric(cls, half_length: float) -> ChordDevice:
        """Middle chord with outer wheels at ``±half_length`` (m) and weights ``1/2``."""
        a = float(half_length)
        if not np.isfinite(a) or a <= 0:
            raise ParameterError("chord", f"half-length must be > 0 m, got {half_length!r}")
        return cls((-a, a), (0.5, 0.5))

    @classmethod
    def three_wheel(cls, a1: float, a2: float) -> ChordDevice:
        """Three-wheel chord: reference line through wheels at ``a1`` and ``a2`` (m).

        The weights interpolate the line linearly to the measuring wheel:
        ``λ1 = a2/(a2-a1)``, ``λ2 = -a1/(a2-a1)``. The usual middle chord has
        ``a1 < 0 < a2``; both on one side (the measuring wheel outside the chord) is
        allowed and gives one negative weight.
        """
        a1, a2 = float(a1), float(a2)
        if a1 == a2:
            raise ParameterError("chord", f"the two reference wheels coincide at {a1:g} m")
        lam1 = a2 / (a2 - a1)
        return cls((a1, a2), (lam1, 1.0 - lam1))

    @classmethod
    def from_offsets(
        cls, offsets: Sequence[float], weights: Sequence[float] | None = None
    ) -> ChordDevice:
        """Device from wheel offsets (m) and, for more than two reference wheels, weights.

        Two offsets without weights give :meth:`three_wheel`. More wheels without
        weights get the least-norm weights satisfying ``Σ λ = 1`` and ``Σ λ a = 0``
        (equal weights for a symmetric set).
        """
        a = [float(v) for v in offsets]
        if weights is not None:
            return cls(tuple(a), tuple(float(v) for v in weights))
        if len(a) == 2:
            return cls.three_wheel(a[0], a[1])
        if len(a) < 2:
            raise ParameterError("chord", f"needs at least two reference wheels, got {len(a)}")
        c = np.vstack([np.ones(len(a)), np.asarray(a)])
        lam = np.linalg.lstsq(c, np.array([1.0, 0.0]), rcond=None)[0]
        return cls(tuple(a), tuple(float(v) for v in lam))

    # ------------------------------------------------------------------ geometry
    @property
    def extent(self) -> tuple[float, float]:
        """Offsets (m) of the rearmost and foremost wheel, measuring wheel included."""
        return min(0.0, self.offsets[0]), max(0.0, self.offsets[-1])

    @property
    def span(self) -> float:
        """Wheelbase of the device, m (first to last wheel)."""
        lo, hi = self.extent
        return hi - lo

    def describe(self) -> str:
        """Short text: offsets and weights."""
        parts = [f"{a:+g} m (λ={w:.6g})" for a, w in zip(self.offsets, self.weights, strict=True)]
        return "wheels at " + ", ".join(parts) + " from the measuring wheel"

    # ------------------------------------------------------------------ transfer function
    def transfer(self, p: np.ndarray | float) -> np.ndarray:
        """Complex transfer function ``H(p) = 1 - Σ λ_i exp(i a_i p)``.

        Parameters
        ----------
        p
            Wavenumber, rad/m (``2π / wavelength``).

        Returns
        -------
        numpy.ndarray
            Complex, dimensionless: reading / road elevation for a harmonic road
            ``exp(i p x)``.
        """
        p_arr = np.asarray(p, dtype=float)
        h = np.ones(p_arr.shape, dtype=complex)
        for a, w in zip(self.offsets, self.weights, strict=True):
            h -= w * np.exp(1j * a * p_arr)
        return h

    def at_wavelength(self, wavelength: np.ndarray | float) -> np.ndarray:
        """``H(2π/λ)`` for wavelengths ``λ`` in m (``inf`` gives 0)."""
        wl = np.asarray(wavelength, dtype=float)
        if np.any(~(wl > 0)):
            raise ParameterError("wavelength", "must be > 0 m")
        return self.transfer(2.0 * np.pi / wl)

    def gain(self, wavelength: np.ndarray | float) -> np.ndarray:
        """Gain ``1/|H|`` (dimensionless) needed to restore a wave of length λ (m);
        ``inf`` at the zeros."""
        with np.errstate(divide="ignore"):
            return 1.0 / np.abs(self.at_wavelength(wavelength))

    # ------------------------------------------------------------------ long waves
    def moment(self, k: int) -> float:
        """``Σ λ_i a_i^k`` in m^k."""
        return float(sum(w * a**k for a, w in zip(self.offsets, self.weights, strict=True)))

    @property
    def long_wave_order(self) -> int:
        """Order of the zero of ``H`` at infinite wavelength (p = 0); 2 for any 3-wheel chord.

        ``H(p) = -Σ_k (i p)^k Σ λ a^k / k!`` for ``k ≥ 1``; the order is the first ``k``
        whose moment is non-zero (moments 0 and 1 vanish by construction).
        """
        scale = max(abs(a) for a in self.offsets)
        for k in range(2, 2 * len(self.offsets) + 2):
            if abs(self.moment(k)) > 1e-9 * scale**k:
                return k
        raise AssertionError("unreachable: a non-trivial set of offsets has a non-zero moment")

    def long_wave_gain(self, wavelength: np.ndarray | float) -> np.ndarray:
        """Asymptotic gain ``1/|H| ≈ k! / (|Σ λ a^k| p^k)`` at long wavelengths (m).

        For a 3-wheel chord (``k = 2``) this is ``λ² / (2π² |Σ λ_i a_i²|)``: a ±1 m
        chord needs about 507× at 100 m and 12 700× at 500 m.
        """
        k = self.long_wave_order
        p = 2.0 * np.pi / np.asarray(wavelength, dtype=float)
        return math.factorial(k) / (abs(self.moment(k)) * p**k)

    # ------------------------------------------------------------------ zeros
    def common_divisor(self, *, resolution: float = OFFSET_RESOLUTION) -> float:
        """Greatest common divisor (m) of the wheel offsets taken to ``resolution`` (m)."""
        ints = [round(abs(a) / resolution) for a in self.offsets]
        g = 0
        for v in ints:
            g = math.gcd(g, v)
        return float(Fraction(g) * Fraction(resolution).limit_denominator(10**12))

    def zeros(
        self,
        min_wavelength: float,
        max_wavelength: float = math.inf,
        *,
        method: ZeroSearch = "auto",
    ) -> np.ndarray:
        """Wavelengths (m, decreasing) in ``[min_wavelength, max_wavelength]`` where ``H = 0``.

        The zero at infinite wavelength is not listed (see :attr:`long_wave_order`).

        ``"analytic"``: ``H(p) = 0`` iff ``Σ λ_i e^{i a_i p} = 1``. With non-negative
        weights (a convex combination of unit phasors) or exactly two reference wheels
        (any signs) this needs every ``e^{i a_i p} = 1``, i.e. the wavelength divides
        every offset: the zeros are ``g/k`` for ``g`` the common divisor of the offsets
        (to :data:`OFFSET_RESOLUTION`); incommensurate offsets have none above the
        resolution. ``"numeric"`` scans ``|H|`` on a grid in ``p`` and refines each local
        minimum (any weights). ``"auto"`` uses the analytic rule where it holds.
        """
        if not (min_wavelength > 0) or not (max_wavelength > min_wavelength):
            raise ParameterError(
                "wavelength", f"need 0 < min < max, got {min_wavelength!r}, {max_wavelength!r}"
            )
        analytic_ok = len(self.offsets) == 2 or min(self.weights) >= 0
        if method == "auto":
            method = "analytic" if analytic_ok else "numeric"
        if method == "analytic":
            if not analytic_ok:
                raise ParameterError(
                    "method", "the common-divisor rule needs 2 reference wheels or weights >= 0"
                )
            g = self.common_divisor()
            kmax = math.floor(g / min_wavelength * (1 + 1e-12))
            wl = np.array([g / k for k in range(1, kmax + 1)])
            return wl[(wl <= max_wavelength * (1 + 1e-12)) & (wl >= min_wavelength * (1 - 1e-12))]
        if method == "numeric":
            return self._numeric_zeros(min_wavelength, max_wavelength)
        raise ParameterError("method", f"unknown method {method!r} (auto, analytic, numeric)")

    def _numeric_zeros(self, min_wavelength: float, max_wavelength: float, tol: float = 1e-9) -> np.ndarray:
        from scipy.optimize import minimize_scalar

        p_lo = 0.0 if math.isinf(max_wavelength) else 2.0 * np.pi / max_wavelength
        p_hi = 2.0 * np.pi / min_wavelength
        amax = max(abs(a) for a in self.offsets)
        dp = 2.0 * np.pi / amax / 64.0
        n = math.ceil((p_hi - p_lo) / dp) + 3
        p = np.linspace(p_lo - dp, p_hi + dp, n)
        f = np.abs(self.transfer(p))
        idx = np.flatnonzero((f[1:-1] <= f[:-2]) & (f[1:-1] <= f[2:])) + 1
        found: list[float] = []
        for i in idx:
            if p[i] <= 0:
                continue
            r = minimize_scalar(
                lambda q: float(np.abs(self.transfer(q))),
                bounds=(max(p[i - 1], 1e-300), p[i + 1]),
                method="bounded",
                options={"xatol": 1e-13 * p[i + 1]},
            )
            # r.x near 0 is the zero at infinite wavelength, reported separately
            if r.fun < tol and max(p_lo, 0.5 * dp) <= r.x <= p_hi * (1 + 1e-12):
                wl = 2.0 * np.pi / r.x
                if not found or abs(found[-1] - wl) > 1e-9 * wl:
                    found.append(wl)
        return np.array(sorted(found, reverse=True))


def parse_chord(text: str, *, weights: str | None = None, name: str = "--chord") -> ChordDevice:
    """Parse a CLI chord ``"-1m,1m"`` (offsets of the reference wheels, comma-separated,
    any length unit) and optional weights ``"0.25,0.25,0.25,0.25"``."""
    from roadvib.units import parse_length

    parts = [s for s in str(text).split(",") if s.strip()]
    if len(parts) < 2:
        raise ParameterError(name, f"give at least two wheel offsets like -1m,1m, got {text!r}")
    offsets = [parse_length(s, name=name, positive=False) for s in parts]
    w = None
    if weights is not None:
        try:
            w = [float(s) for s in weights.split(",")]
        except ValueError:
            raise ParameterError("--weights", f"cannot read {weights!r} as numbers") from None
    return ChordDevice.from_offsets(offsets, w)


# ---------------------------------------------------------------------- forward model
def _shift_parts(offset: float, dx: float) -> tuple[int, float]:
    s = offset / dx
    k = math.floor(s + 1e-9)
    f = s - k
    if abs(f) < 1e-9 or abs(f - 1) < 1e-9:
        return round(s), 0.0
    return k, f


def chord_readings(
    elevation: np.ndarray, dx: float, device: ChordDevice
) -> tuple[np.ndarray, int]:
    """Readings of ``device`` over elevations sampled every ``dx`` (array kernel).

    Parameters
    ----------
    elevation
        Road elevation, m, shape ``(..., n)`` (distance on the last axis).
    dx
        Sample spacing, m.
    device
        The chord.

    Returns
    -------
    readings : numpy.ndarray
        ``m(x_i) = y(x_i) - Σ λ_j y(x_i + a_j)``, m, for every grid point ``x_i`` where all
        wheels are on the profile (no extrapolation). Offsets that are not a multiple of
        ``dx`` are read by linear interpolation between neighbouring samples (exact for
        offsets on the grid).
    first : int
        Index in ``elevation`` of the first reading.
    """
    z = np.asarray(elevation, dtype=float)
    n = z.shape[-1]
    parts = [_shift_parts(a, dx) for a in device.offsets]
    lo = max(0, *(-k for k, _ in parts))
    hi = min(n - 1, *(n - 1 - (k + (1 if f else 0)) for k, f in parts))
    if hi < lo:
        raise ParameterError(
            "chord",
            f"the device ({device.span:g} m between end wheels) is longer than the profile "
            f"({(n - 1) * dx:g} m): no position has every wheel on the road",
        )
    m = z[..., lo : hi + 1].copy()
    for (k, f), w in zip(parts, device.weights, strict=True):
        seg = z[..., lo + k : hi + 1 + k]
        if f:
            seg = (1.0 - f) * seg + f * z[..., lo + k + 1 : hi + 2 + k]
        m -= w * seg
    return m, lo


def measure(
    profile: Profile,
    device: ChordDevice,
    *,
    noise: float = 0.0,
    seed: int | None = None,
) -> Profile:
    """What ``device`` reads while towed over ``profile`` (forward model).

    Parameters
    ----------
    profile
        True road profile (every track is measured).
    device
        The chord.
    noise
        RMS of white measurement noise added to every reading, m (0: none).
    seed
        Seed of the noise generator.

    Returns
    -------
    Profile
        Readings, m, on the profile grid at the chainages of the measuring wheel where
        every wheel is on the road: the record is shortened by the rear overhang
        ``-min(0, min a)`` at the start and the front overhang ``max(0, max a)`` at the
        end. ``metadata`` records ``quantity="chord_reading"`` and the device.

    Examples
    --------
    >>> import numpy as np
    >>> road = Profile.from_arrays(np.sin(2 * np.pi * np.arange(1001) * 0.01 / 4.0), 0.01)
    >>> r = measure(road, ChordDevice.symmetric(1.0))
    >>> round(float(r.start), 2), round(float(r.end), 2)
    (1.0, 9.0)
    """
    m, first = chord_readings(profile.elevation, profile.dx, device)
    if noise < 0 or not np.isfinite(noise):
        raise ParameterError("noise", f"must be >= 0 m, got {noise!r}")
    if noise > 0:
        m = m + np.random.default_rng(seed).normal(0.0, noise, m.shape)
    meta = dict(profile.metadata)
    meta.update(
        quantity="chord_reading",
        chord_offsets_m=list(device.offsets),
        chord_weights=list(device.weights),
        measurement_noise_m=float(noise),
    )
    x0 = profile.start + first * profile.dx
    events = tuple(e for e in profile.events if x0 <= e.chainage_m <= x0 + (m.shape[-1] - 1) * profile.dx)
    return Profile(
        m, profile.dx, x0, profile.track_names, profile.name, meta, events
    )
