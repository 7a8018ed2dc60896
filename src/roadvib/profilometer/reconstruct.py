"""Recovering the road from chord-profilometer readings: regularised deconvolution.

The readings are the road filtered by the chord's transfer function ``H(p)``
(:mod:`roadvib.profilometer.measurement`). The inverse filter is designed in the spatial-frequency
domain ``n = p/2π`` (cycles/m) as a band-limited Wiener (or Tikhonov) deconvolution

    G(n) = B(n) · conj(H) / (|H|² + q(n)),

turned into a finite impulse response (FIR) and applied to any record length by
overlap-save FFT convolution in chunks, so working memory is set by the chunk, not by
the record.

Band ``B(n)``
    1 for wavelengths in ``[min_wavelength, max_wavelength]``, falling to 0 with a
    raised cosine in ``log n`` out to ``max_wavelength · long_taper`` (default ×2) and
    down to ``min_wavelength / short_taper`` (default ÷1.25). Content outside is removed.

Regularisation ``q(n)`` (the rule; override with ``method``/``epsilon``/``reference``)
    ``"wiener"`` (default): ``q(n) = 2 σ² dx / Gd_ref(n)``, the ratio of the one-sided
    PSD of white reading noise of RMS ``σ`` (m) sampled every ``dx`` to a reference
    road PSD ``Gd_ref(n) = Gd(n0)(n/n0)^-w`` (ISO 8608; default class A geometric mean,
    ``Gd(n0) = 16e-6 m³``, ``w = 2``: the smoothest class, hence the most cautious
    choice for any real road). ``"tikhonov"``: constant ``q = ε``; by default ``ε`` is
    the Wiener ratio at the long-wave band edge ``n = 1/max_wavelength``. At
    wavelengths below twice the device span (where zeros can lie) ``q`` is at least
    ``q_min = ¼ (8π·span/L)⁴`` with ``L`` the FIR half-length (m), so that every notch is
    wide enough for its ringing to fit in the FIR (matters only for noise ≪ 1e-5 m).

Zeros of ``H``
    ``G`` is finite everywhere (``|G| ≤ 1/(2√q)``); around each zero inside the band the
    recovered fraction ``R(n) = B |H|²/(|H|²+q)`` dips to 0. The stop bands where
    ``R < 1/2`` are reported.

Infinite wavelength
    ``H`` has a double zero at ``p = 0``: the readings carry no information on offset
    or grade, and ``B`` removes everything longer than ``max_wavelength · long_taper``.
    The reconstruction has zero offset and grade by construction (reported).

Ends
    The readings are extended by even reflection about each end sample over the half
    length of the FIR, which avoids the step a zero padding would make. Results
    within ``edge`` = ``max_wavelength`` of each end are less reliable (reported as
    ``edge_m``; the tests exclude it). A record shorter than ``4·max_wavelength`` is
    refused (:class:`~roadvib.errors.AnalysisError`).

References
----------
.. [1] Barbosa, R. S. (2012), §3 (recovering wavelengths up to 100 m, 500 m in the
       reconstruction); corrections in ``docs/method.md`` §7.
.. [2] Hansen, P. C. (2010), *Discrete Inverse Problems*, SIAM, ch. 4 (Tikhonov and
       Wiener filters as filter factors ``|H|²/(|H|²+q)``).
.. [3] Oppenheim, A. V. & Schafer, R. W., *Discrete-Time Signal Processing*, §8.7.3
       (overlap-save block convolution).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.fft as sfft
from scipy.signal import get_window

from roadvib.errors import AnalysisError, ParameterError
from roadvib.profile import Profile
from roadvib.profilometer.measurement import ChordDevice
from roadvib.results import concise_repr, table_frame
from roadvib.standards.iso_8608 import CLASS_GD_N0, N0
from roadvib.vocab import ReconstructResample, Regularisation

__all__ = [
    "Band",
    "InverseFilter",
    "Reconstruction",
    "band_error",
    "reconstruct",
]

#: Record length needed, in multiples of ``max_wavelength``.
MIN_RECORD_FACTOR = 4.0
#: Half-length of the FIR in multiples of ``max_wavelength · long_taper``.
FIR_HALF_FACTOR = 4.0
UNOBSERVABLE = (
    "offset and grade are not observable (double zero of H at infinite wavelength): "
    "the reconstruction has zero offset and grade; waves longer than the band are removed"
)


@dataclass(frozen=True)
class Band:
    """Wavelength band of a reconstruction, m.

    Attributes
    ----------
    min_wavelength, max_wavelength
        Edges of the fully recovered band, m.
    long_taper, short_taper
        The band falls to zero at ``max_wavelength·long_taper`` and
        ``min_wavelength/short_taper`` (raised cosine in log spatial frequency).
    """

    min_wavelength: float = 0.2
    max_wavelength: float = 100.0
    long_taper: float = 2.0
    short_taper: float = 1.25

    def __post_init__(self) -> None:
        if not (0 < self.min_wavelength < self.max_wavelength < math.inf):
            raise ParameterError(
                "band", f"need 0 < min wavelength < max wavelength, got "
                f"{self.min_wavelength!r} … {self.max_wavelength!r} m",
            )
        if not (self.long_taper > 1 and self.short_taper > 1):
            raise ParameterError("taper", "band tapers must be > 1")

    def window(self, n: np.ndarray) -> np.ndarray:
        """Band weight ``B(n)`` (0…1) at spatial frequencies ``n`` (cycles/m; sign ignored)."""
        an = np.abs(np.asarray(n, dtype=float))
        out = np.zeros(an.shape)
        pos = an > 0
        ln = np.log(an[pos])
        n_long = 1.0 / self.max_wavelength
        n_short = 1.0 / self.min_wavelength
        t_lo = np.clip((ln - math.log(n_long / self.long_taper)) / math.log(self.long_taper), 0, 1)
        t_hi = np.clip((math.log(n_short * self.short_taper) - ln) / math.log(self.short_taper), 0, 1)
        out[pos] = (0.5 - 0.5 * np.cos(np.pi * t_lo)) * (0.5 - 0.5 * np.cos(np.pi * t_hi))
        return out


@dataclass(frozen=True, eq=False)
class InverseFilter:
    """Band-limited regularised inverse of a chord, as an FIR on a grid of spacing ``dx``.

    Build with :meth:`design`; apply with :meth:`apply`.

    Attributes
    ----------
    device, dx, band, noise
        The chord, the sample spacing (m), the band, the reading-noise RMS (m).
    method
        ``"wiener"`` or ``"tikhonov"``.
    reference_gd_n0, waviness
        Reference road PSD of the Wiener rule (m³ at ``n0 = 0.1`` cycles/m, exponent).
    epsilon
        Tikhonov constant (``None`` for Wiener).
    fir
        Impulse response, centred: ``fir[half + j]`` weights the reading ``j`` samples
        behind the output point.
    """

    device: ChordDevice
    dx: float
    band: Band
    noise: float
    method: Regularisation
    reference_gd_n0: float
    waviness: float
    epsilon: float | None
    fir: np.ndarray = field(repr=False)

    @property
    def half(self) -> int:
        """Half-length of the FIR, samples."""
        return (self.fir.size - 1) // 2

    @classmethod
    def design(
        cls,
        device: ChordDevice,
        dx: float,
        *,
        band: Band | None = None,
        noise: float = 1e-5,
        method: Regularisation = "wiener",
        reference_gd_n0: float = CLASS_GD_N0["A"],
        waviness: float = 2.0,
        epsilon: float | None = None,
    ) -> InverseFilter:
        """Design the FIR inverse (see the module docstring for the rule).

        Parameters
        ----------
        device
            The chord.
        dx
            Sample spacing of the readings, m.
        band
            Wavelength band (default 0.2–100 m).
        noise
            RMS of the white reading noise, m (> 0 for Wiener).
        method
            ``"wiener"`` or ``"tikhonov"``.
        reference_gd_n0, waviness
            Reference ISO 8608 PSD for the Wiener rule, m³ at ``n0``, and ``w``.
        epsilon
            Tikhonov constant (dimensionless, added to ``|H|²``).
        """
        band = band or Band()
        if not (dx > 0 and math.isfinite(dx)):
            raise ParameterError("dx", f"must be > 0 m, got {dx!r}")
        if band.min_wavelength < 2 * dx:
            raise ParameterError(
                "min_wavelength",
                f"{band.min_wavelength:g} m is below the Nyquist wavelength 2·dx = {2 * dx:g} m",
            )
        if method not in ("wiener", "tikhonov"):
            raise ParameterError("method", f"unknown regularisation {method!r} (wiener, tikhonov)")
        if not (math.isfinite(noise) and noise >= 0):
            raise ParameterError("noise", f"must be >= 0 m, got {noise!r}")
        if method == "wiener" and noise == 0:
            raise ParameterError("noise", "Wiener regularisation needs a noise level > 0 m")
        if not (reference_gd_n0 > 0):
            raise ParameterError("reference", f"reference Gd(n0) must be > 0 m³, got {reference_gd_n0!r}")
        if method == "tikhonov":
            if epsilon is None:
                if noise == 0:
                    raise ParameterError("epsilon", "give epsilon or a noise level > 0 m")
                epsilon = float(
                    2 * noise**2 * dx / (reference_gd_n0 * ((1 / band.max_wavelength) / N0) ** -waviness)
                )
            if not (epsilon > 0):
                raise ParameterError("epsilon", f"must be > 0, got {epsilon!r}")
        else:
            epsilon = None
        half = math.ceil(FIR_HALF_FACTOR * band.max_wavelength * band.long_taper / dx)
        n_design = 1 << math.ceil(math.log2(8 * half))
        proto = cls(device, float(dx), band, float(noise), method, float(reference_gd_n0),
                    float(waviness), epsilon, np.zeros(1))
        n = sfft.rfftfreq(n_design, dx)
        g = sfft.irfft(proto.ideal(n), n_design)
        idx = np.arange(-half, half + 1)
        fir = g[idx % n_design] * get_window(("tukey", 0.5), 2 * half + 1, fftbins=False)
        fir.setflags(write=False)
        return cls(device, float(dx), band, float(noise), method, float(reference_gd_n0),
                   float(waviness), epsilon, fir)

    # ------------------------------------------------------------------ responses
    def q(self, n: np.ndarray) -> np.ndarray:
        """Regularisation term ``q(n)`` added to ``|H|²`` (dimensionless)."""
        an = np.abs(np.asarray(n, dtype=float))
        if self.method == "tikhonov":
            assert self.epsilon is not None
            q = np.full(an.shape, self.epsilon)
        else:
            ref = self.reference_gd_n0 * (np.maximum(an, 1e-12) / N0) ** (-self.waviness)
            q = 2.0 * self.noise**2 * self.dx / ref
        # Notch floor: near a zero |H|² ≈ (a δp)⁴/4, so the notch of G is about
        # (4q)^¼/(2π·span) cycles/m wide and rings over the inverse of that; keep it
        # within a quarter of the FIR half-length (only where zeros can be, λ < 2·span).
        half_m = FIR_HALF_FACTOR * self.band.max_wavelength * self.band.long_taper
        q_min = 0.25 * (8.0 * np.pi * self.device.span / half_m) ** 4
        return np.where(an >= 0.5 / self.device.span, np.maximum(q, q_min), q)

    def ideal(self, n: np.ndarray) -> np.ndarray:
        """Designed inverse ``G(n) = B conj(H)/(|H|²+q)`` at ``n`` cycles/m (complex)."""
        n = np.asarray(n, dtype=float)
        h = self.device.transfer(2 * np.pi * n)
        return self.band.window(n) * np.conj(h) / (np.abs(h) ** 2 + self.q(n))

    def response(self, n: np.ndarray) -> np.ndarray:
        """Frequency response of the FIR actually applied, at ``n`` cycles/m (complex)."""
        n = np.asarray(n, dtype=float)
        j = np.arange(-self.half, self.half + 1)
        # y[i] = Σ_j fir[half+j] x[i-j]  =>  G(n) = Σ_j fir[half+j] e^{-2πi n j dx}
        out = np.empty(n.shape, dtype=complex)
        flat_n, flat_o = n.ravel(), out.ravel()
        for s in range(0, flat_n.size, 256):
            ph = np.exp(-2j * np.pi * np.outer(flat_n[s : s + 256], j * self.dx))
            flat_o[s : s + 256] = ph @ self.fir
        return out

    def recovery(self, wavelength: np.ndarray | float) -> np.ndarray:
        """Fraction of the road recovered at each wavelength (m):
        ``R = B |H|²/(|H|²+q)`` (0…1; the filter factor)."""
        wl = np.asarray(wavelength, dtype=float)
        n = 1.0 / wl
        h = self.device.transfer(2 * np.pi * n)
        return self.band.window(n) * np.abs(h) ** 2 / (np.abs(h) ** 2 + self.q(n))

    def stop_bands(self, *, threshold: float = 0.5) -> list[tuple[float, float, float]]:
        """Intervals inside the band where the recovery is below ``threshold``.

        Returns
        -------
        list of (zero_wavelength, short_edge, long_edge)
            In m, one per zero of ``H`` inside the band.
        """
        b = self.band
        zeros = self.device.zeros(b.min_wavelength, b.max_wavelength)
        out = []
        for z in zeros:
            n0 = 1.0 / z
            n = n0 * (1 + np.linspace(-0.5, 0.5, 4001) * min(1.0, z / self.device.span))
            r = self.recovery(1.0 / n)
            low = r < threshold
            i0 = int(np.argmin(np.abs(n - n0)))
            lo = i0
            while lo > 0 and low[lo - 1]:
                lo -= 1
            hi = i0
            while hi < n.size - 1 and low[hi + 1]:
                hi += 1
            out.append((float(z), float(1.0 / n[hi]), float(1.0 / n[lo])))
        return out

    def noise_gain(self) -> float:
        """RMS of the output per unit RMS of white reading noise: ``sqrt(Σ fir²)``."""
        return float(np.sqrt(np.sum(self.fir**2)))

    # ------------------------------------------------------------------ application
    def chunk_size(self, chunk: int | None = None) -> int:
        """FFT block length used by :meth:`apply`: the smallest power of two ≥ 2× the FIR
        length (at least 2^16). Measured fastest at 1 cm: larger blocks fall out of cache."""
        need = 2 * self.fir.size
        if chunk is not None:
            if chunk < self.fir.size + 1:
                raise ParameterError("chunk", f"must exceed the FIR length {self.fir.size}, got {chunk}")
            return int(chunk)
        return max(1 << 16, 1 << math.ceil(math.log2(need)))

    def apply(
        self, readings: np.ndarray, *, out: np.ndarray | None = None, chunk: int | None = None
    ) -> np.ndarray:
        """Filter one track of readings (m) by overlap-save; returns the elevation, m.

        The input is read and ``out`` written block by block; besides them the work
        uses about ``5 × chunk`` float64 values (the block, its spectrum, the filter
        spectrum), whatever the record length.
        """
        x = np.asarray(readings, dtype=float)
        if x.ndim != 1:
            raise ParameterError("readings", "apply() filters one track (1-D array)")
        nx = x.size
        if out is None:
            out = np.empty(nx)
        big_l = self.fir.size
        c = self.half
        f = self.chunk_size(chunk)
        step = f - big_l + 1
        hspec = sfft.rfft(self.fir, f)
        # even reflection about the end samples: x[-j] = x[j], x[n-1+j] = x[n-1-j]
        pre_n = min(c, nx - 1)
        pre = x[1 : pre_n + 1][::-1].copy()
        post = x[nx - 1 - pre_n : nx - 1][::-1].copy()
        buf = np.zeros(f)
        for s in range(0, nx, step):
            # segment = x_pad[s : s+f], x_pad[i] = x[i - c]
            buf[:] = 0.0
            lo, hi = s - c, s - c + f
            # reflected head
            a0, a1 = max(lo, -pre_n), min(hi, 0)
            if a1 > a0:
                buf[a0 - lo : a1 - lo] = pre[a0 + pre_n : a1 + pre_n]
            b0, b1 = max(lo, 0), min(hi, nx)
            if b1 > b0:
                buf[b0 - lo : b1 - lo] = x[b0:b1]
            t0, t1 = max(lo, nx), min(hi, nx + pre_n)
            if t1 > t0:
                buf[t0 - lo : t1 - lo] = post[t0 - nx : t1 - nx]
            spec = sfft.rfft(buf, overwrite_x=False, workers=1)
            spec *= hspec
            y = sfft.irfft(spec, f, overwrite_x=True, workers=1)
            m = min(step, nx - s)
            out[s : s + m] = y[big_l - 1 : big_l - 1 + m]
        return out

    __repr__ = concise_repr

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary: the design (spacing and band in m, noise in m) and the FIR."""
        return {"device": {"offsets_m": list(self.device.offsets), "weights": list(self.device.weights)},
                "dx_m": self.dx, "band_m": [self.band.min_wavelength, self.band.max_wavelength],
                "noise_m": self.noise, "method": self.method, "reference_gd_n0_m3": self.reference_gd_n0,
                "waviness": self.waviness, "epsilon": self.epsilon, "fir": self.fir.tolist()}

    def to_frame(self) -> Any:
        """:class:`pandas.DataFrame` of the FIR: ``lag_m`` (distance behind the output
        point, m) and ``weight``."""
        half = self.fir.size // 2
        return table_frame({"lag_m": (np.arange(self.fir.size) - half) * self.dx, "weight": self.fir})


@dataclass(frozen=True, eq=False)
class Reconstruction:
    """Result of :func:`reconstruct`.

    Attributes
    ----------
    profile
        Reconstructed elevation, m (offset and grade are zero: not observable).
    filter
        The :class:`InverseFilter` used (band, rule, FIR).
    zeros
        Wavelengths (m) inside the band where the chord reads nothing.
    stop_bands
        ``(zero, short_edge, long_edge)`` wavelength intervals (m) recovered < 50 %.
    edge_m
        Distance from each end (m) within which the result is less reliable.
    predicted_noise_rms
        RMS (m) of the reconstruction error due to the reading noise alone.
    resample
        Description of the resampling applied (``None`` if none).
    unobservable
        What the device cannot see and how the result handles it.
    """

    profile: Profile
    filter: InverseFilter
    zeros: tuple[float, ...]
    stop_bands: tuple[tuple[float, float, float], ...]
    edge_m: float
    predicted_noise_rms: float
    resample: str | None = None
    unobservable: str = UNOBSERVABLE

    @property
    def valid_range(self) -> tuple[float, float]:
        """Chainages (m) of the reliable part: ``edge_m`` in from each end."""
        return self.profile.start + self.edge_m, self.profile.end - self.edge_m

    __repr__ = concise_repr

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary: the design and what it recovers (SI units in the key names)."""
        f = self.filter
        return {
            "device": {"offsets_m": list(f.device.offsets), "weights": list(f.device.weights)},
            "band_m": [f.band.min_wavelength, f.band.max_wavelength],
            "band_taper_to_m": [f.band.min_wavelength / f.band.short_taper,
                                f.band.max_wavelength * f.band.long_taper],
            "regularisation": f.method,
            "noise_m": f.noise,
            "reference_gd_n0_m3": f.reference_gd_n0 if f.method == "wiener" else None,
            "epsilon": f.epsilon,
            "gain_at_max_wavelength": float(f.device.gain(f.band.max_wavelength)),
            "zeros_in_band_m": list(self.zeros),
            "stop_bands_m": [list(s) for s in self.stop_bands],
            "edge_m": self.edge_m,
            "valid_range_m": list(self.valid_range),
            "predicted_noise_rms_m": self.predicted_noise_rms,
            "fir_length_m": (f.fir.size - 1) * f.dx,
            "resample": self.resample,
            "unobservable": self.unobservable,
            "n_samples": self.profile.n_samples,
            "dx_m": self.profile.dx,
            "start_m": self.profile.start,
        }

    def to_frame(self) -> Any:
        """:class:`pandas.DataFrame` of the reconstructed profile: ``distance_m`` and one
        elevation column per track (m), ``reliable`` inside :attr:`valid_range`."""
        x = self.profile.distance
        lo, hi = self.valid_range
        return table_frame({"distance_m": x,
                            **{f"elevation_{n}_m": self.profile.elevation[i]
                               for i, n in enumerate(self.profile.track_names)},
                            "reliable": (x >= lo) & (x <= hi)})


def reconstruct(
    readings: Profile,
    device: ChordDevice,
    *,
    min_wavelength: float = 0.2,
    max_wavelength: float = 100.0,
    noise: float = 1e-5,
    method: Regularisation = "wiener",
    reference_gd_n0: float = CLASS_GD_N0["A"],
    waviness: float = 2.0,
    epsilon: float | None = None,
    resample: float | None = None,
    resample_method: ReconstructResample = "anti-alias",
    chunk: int | None = None,
) -> Reconstruction:
    """Recover the road elevation from chord readings.

    Parameters
    ----------
    readings
        Chord readings, m (every track is reconstructed), uniform grid, no NaN.
    device
        The chord that made them.
    min_wavelength, max_wavelength
        Band fully recovered, m (default 0.2–100 m; up to 500 m and more if the record
        is at least ``4 × max_wavelength`` long).
    noise
        RMS of the white reading noise, m (sets the regularisation).
    method, reference_gd_n0, waviness, epsilon
        Regularisation rule (see :mod:`roadvib.profilometer.reconstruct`).
    resample
        Output spacing, m (e.g. 0.5 as in the paper), or ``None`` to keep ``dx``.
    resample_method
        ``"anti-alias"``: the band's short edge is raised to ``2·resample·short_taper``
        so nothing aliases, then the result is interpolated onto the new grid.
        ``"average"``: block averages as profilers do (:meth:`Profile.resample`),
        keeping the requested band (waves between 2·resample and min_wavelength alias).
    chunk
        FFT block length (samples); default: a power of two ≥ 2× the FIR length.

    Returns
    -------
    Reconstruction

    Raises
    ------
    ParameterError
        Readings with NaN (gaps), bad band or options.
    AnalysisError
        A record shorter than ``4 × max_wavelength``.

    Examples
    --------
    >>> import numpy as np
    >>> from roadvib.profilometer.measurement import ChordDevice, measure
    >>> x = np.arange(0, 2000, 0.05)
    >>> road = Profile.from_arrays(0.01 * np.sin(2 * np.pi * x / 40), 0.05)
    >>> dev = ChordDevice.symmetric(1.0)
    >>> rec = reconstruct(measure(road, dev), dev, max_wavelength=100)
    >>> lo, hi = rec.valid_range
    >>> mid = rec.profile.crop(lo + 500, hi - 500)  # the ends' reflection fades over a few 100 m
    >>> err = mid.track(0) - road.crop(lo + 500, hi - 500).track(0)
    >>> bool(np.sqrt(np.mean(err**2)) < 1e-5)
    True
    """
    z = readings.elevation
    bad = ~np.isfinite(z)
    if bad.any():
        t, i = np.argwhere(bad)[0]
        raise ParameterError(
            "readings",
            f"{int(bad.sum())} missing/non-finite readings (first on track "
            f"{readings.track_names[t]!r} at {readings.start + i * readings.dx:.3f} m); "
            "split the record at the gaps and reconstruct each part",
        )
    if resample is not None:
        if not (resample > 0):
            raise ParameterError("resample", f"must be > 0 m, got {resample!r}")
        if resample_method not in ("anti-alias", "average"):
            raise ParameterError("resample_method", f"unknown {resample_method!r} (anti-alias, average)")
    band = Band(min_wavelength, max_wavelength)
    note = None
    if resample is not None and resample_method == "anti-alias":
        floor = 2.0 * resample * band.short_taper
        if floor > band.min_wavelength:
            if floor >= band.max_wavelength:
                raise ParameterError("resample", f"{resample:g} m leaves no band below {max_wavelength:g} m")
            band = Band(floor, max_wavelength)
        note = f"anti-aliased to {band.min_wavelength:g} m, interpolated to {resample:g} m"
    elif resample is not None:
        note = f"block average to {resample:g} m"
    need = MIN_RECORD_FACTOR * band.max_wavelength
    if readings.length < need:
        raise AnalysisError(
            f"max wavelength {band.max_wavelength:g} m needs a record of at least "
            f"{need:g} m ({MIN_RECORD_FACTOR:g}×); the readings cover {readings.length:g} m"
        )
    filt = InverseFilter.design(
        device, readings.dx, band=band, noise=noise, method=method,
        reference_gd_n0=reference_gd_n0, waviness=waviness, epsilon=epsilon,
    )
    y = np.empty(z.shape)
    for t in range(z.shape[0]):
        filt.apply(z[t], out=y[t], chunk=chunk)
    meta = dict(readings.metadata)
    meta.update(quantity="elevation", reconstructed_from="chord_reading",
                reconstruction_band_m=[band.min_wavelength, band.max_wavelength])
    prof = readings.with_elevation(y, metadata=meta)
    if resample is not None:
        prof = prof.resample(resample, method="linear" if resample_method == "anti-alias" else "average")
    return Reconstruction(
        profile=prof,
        filter=filt,
        zeros=tuple(float(v) for v in device.zeros(band.min_wavelength, band.max_wavelength)),
        stop_bands=tuple(filt.stop_bands()),
        edge_m=float(band.max_wavelength),
        predicted_noise_rms=float(noise * filt.noise_gain()),
        resample=note,
    )


def band_error(
    true: np.ndarray, estimate: np.ndarray, dx: float, band_m: tuple[float, float], *, segment_m: float = 1600.0
) -> float:
    """Relative RMS error of ``estimate`` against ``true`` in a wavelength band.

    ``sqrt(Σ|FFT(w·(estimate − true))|² / Σ|FFT(w·true)|²)`` over the FFT bins whose
    wavelength lies in ``band_m``, summed over Hann-windowed segments of ``segment_m``
    (50 % overlap). Windowed segments keep the large content outside the band from leaking
    into it, which brick-wall or IIR band-passes of the whole record do not.

    Parameters
    ----------
    true, estimate
        Elevations on the same grid, m (same length, at least one segment).
    dx
        Sample spacing, m.
    band_m
        ``(shortest, longest)`` wavelength, m.
    segment_m
        Segment length, m (at least a few times the longest wavelength).

    Returns
    -------
    float
        The relative error (0.01 = 1 %).
    """
    import scipy.fft as sfft

    t = np.asarray(true, dtype=float)
    e = np.asarray(estimate, dtype=float)
    ns = round(segment_m / dx)
    if t.shape != e.shape or t.size < ns or ns < 2:
        raise ParameterError("band_error", f"need equal records of at least segment_m = {segment_m:g} m")
    w = np.hanning(ns)
    f = sfft.rfftfreq(ns, dx)
    sel = (f >= 1 / band_m[1]) & (f <= 1 / band_m[0])
    num = den = 0.0
    for s0 in range(0, t.size - ns + 1, ns // 2):
        a = sfft.rfft(t[s0 : s0 + ns] * w)[sel]
        b = sfft.rfft(e[s0 : s0 + ns] * w)[sel]
        num += float(np.sum(np.abs(b - a) ** 2))
        den += float(np.sum(np.abs(a) ** 2))
    return float(np.sqrt(num / den))
