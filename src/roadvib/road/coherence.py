"""Two wheel paths: their cross-spectral matrix, left/right coherence, and a generator of
correlated tracks.

Cross-spectral matrix
---------------------
For tracks ``a, b`` with spatial Fourier amplitudes ``Z_a(n)`` the one-sided cross-spectral
density is ``S_ab(n) = E[Z_a Z_b*]`` (m³, per cycle/m), so ``S_aa`` is the usual PSD and
``S_ba = S_ab*``. The (magnitude-squared) coherence is ``γ² = |S_ab|² / (S_aa S_bb)``; the
*coherence function* of road models, ``γ(n) = S_ab / √(S_aa S_bb)``, is real when the road
has no preferred lateral direction. Note: :func:`scipy.signal.csd` returns
``E[X* Y]``, i.e. ``S_ba`` in this convention.

Sources: a measured two-track :class:`~roadvib.profile.base.Profile` (Welch in space with
:func:`scipy.signal.csd`) or a model, an ISO 8608 level ``Gd(n) = Gd(n0)(n/n0)^-w`` with
the isotropic-surface coherence of Dodds & Robson [1]_: for a homogeneous isotropic
surface with that profile PSD, tracks ``B`` apart have

    γ(n) = 2/Γ(ν) · (x/2)^ν · K_ν(x),    x = 2π n B,  ν = w/2,

(``K_ν`` the modified Bessel function of the second kind), which for ``w = 2`` is
``γ = x K₁(x)``. It follows from the 2-D spectrum ``∝ |κ|^-(w+1)`` integrated across the
road with the phase factor ``e^{2πi m B}``.

Response
--------
A vehicle with inputs on both tracks (full car, seated full car) responds to this matrix
through the power kernel :mod:`roadvib.response.power` (``G_y = Σ_ab H_a S_ab H_b*`` with
``H_a`` the FRF summed over track ``a``'s inputs with their delays; docs/method.md §3);
the vehicle's input model is built by :func:`roadvib.response.inputs.track_inputs`.

References
----------
.. [1] Dodds, C. J. & Robson, J. D. (1973). The description of road surface roughness.
       *J. Sound Vib.* 31(2), 175–183.
.. [2] Bogsjö, K. (2008). Coherence of road roughness in left and right wheel-path.
       *Vehicle System Dynamics* 46(S1), 599–609 (measured coherence of Swedish roads;
       the paper's suggested next step).
.. [3] ISO 8608:2016 Mechanical vibration — Road surface profiles — Reporting of measured data.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.signal
import scipy.special

from roadvib.errors import AnalysisError, ParameterError
from roadvib.profile import Profile
from roadvib.results import concise_repr, table_frame
from roadvib.serialize import to_jsonable
from roadvib.standards import iso_8608

__all__ = [
    "TwoTrackSpectrum",
    "generate_two_track",
    "isotropic_coherence",
    "two_track_spectrum",
]


def isotropic_coherence(n: np.ndarray | float, track_width_m: float, *, waviness: float = 2.0) -> np.ndarray:
    """Coherence function of two parallel tracks of an isotropic road (Dodds & Robson 1973).

    Parameters
    ----------
    n
        Spatial frequency, cycles/m (>= 0).
    track_width_m
        Distance between the tracks, m (> 0).
    waviness
        Exponent ``w`` of the profile PSD ``∝ n^-w`` (> 0; 2 for ISO 8608 classes).

    Returns
    -------
    numpy.ndarray
        Real ``γ(n) = 2/Γ(w/2) (x/2)^(w/2) K_(w/2)(x)``, ``x = 2π n B``; 1 at ``n = 0``,
        decreasing to 0 for wavelengths much shorter than the track width.
    """
    if not track_width_m > 0:
        raise ParameterError("track_width_m", f"must be > 0 m, got {track_width_m!r}")
    if not waviness > 0:
        raise ParameterError("waviness", f"must be > 0, got {waviness!r}")
    nu = waviness / 2.0
    x = 2 * np.pi * np.abs(np.asarray(n, dtype=float)) * track_width_m
    safe = np.where(x > 1e-12, x, 1.0)
    with np.errstate(under="ignore"):
        g = 2.0 / scipy.special.gamma(nu) * (safe / 2) ** nu * scipy.special.kv(nu, safe)
    return np.where(x > 1e-12, np.nan_to_num(g, nan=0.0), 1.0)


@dataclass(frozen=True, eq=False)
class TwoTrackSpectrum:
    """Cross-spectral matrix of two tracks versus spatial frequency.

    Attributes
    ----------
    n
        Spatial frequencies, cycles/m, ``(k,)``, increasing, > 0.
    S
        One-sided cross-spectral matrix ``S[a, b, k] = E[Z_a Z_b*]``, m³, ``(2, 2, k)``.
    track_names
        Names of the two tracks.
    source
        ``"profile"`` (measured, Welch) or the model name.
    segments
        Number of Welch segments averaged (0 for a model).
    """

    n: np.ndarray
    S: np.ndarray
    track_names: tuple[str, str] = ("left", "right")
    source: str = ""
    segments: int = 0

    @property
    def wavelength_m(self) -> np.ndarray:
        """Wavelength ``1/n``, m."""
        return 1.0 / self.n

    @property
    def coherence(self) -> np.ndarray:
        """Magnitude-squared coherence ``|S_lr|² / (S_ll S_rr)``, ``(k,)``, in [0, 1]."""
        den = (self.S[0, 0] * self.S[1, 1]).real
        return np.where(den > 0, np.abs(self.S[0, 1]) ** 2 / np.where(den > 0, den, 1.0), 0.0)

    @property
    def coherence_function(self) -> np.ndarray:
        """Complex normalised cross-spectrum ``S_lr / √(S_ll S_rr)``, ``(k,)``."""
        den = np.sqrt((self.S[0, 0] * self.S[1, 1]).real)
        return np.where(den > 0, self.S[0, 1] / np.where(den > 0, den, 1.0), 0.0)

    def at(self, n: np.ndarray) -> np.ndarray:
        """``S`` linearly interpolated to spatial frequencies ``n`` (zero outside), ``(2, 2, len(n))``."""
        n = np.asarray(n, dtype=float)
        out = np.zeros((2, 2, n.size), dtype=complex)
        for a in range(2):
            for b in range(2):
                re = np.interp(n, self.n, self.S[a, b].real, left=0.0, right=0.0)
                im = np.interp(n, self.n, self.S[a, b].imag, left=0.0, right=0.0)
                out[a, b] = re + 1j * im
        return out

    def coherence_function_at(self, n: np.ndarray) -> np.ndarray:
        """Complex coherence function ``S_lr/√(S_ll S_rr)`` at spatial frequencies ``n``
        (cycles/m), interpolated linearly in ``log n`` (real and imaginary parts, so
        ``|γ| ≤ 1`` is kept) and held constant outside the spectrum's range."""
        ln = np.log(np.asarray(n, dtype=float))
        cf = self.coherence_function
        lg = np.log(self.n)
        return np.interp(ln, lg, cf.real) + 1j * np.interp(ln, lg, cf.imag)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready table (lists): wavelength, n, both PSDs, coherence and its phase."""
        cf = self.coherence_function
        return to_jsonable({
            "tracks": list(self.track_names),
            "source": self.source,
            "segments": self.segments,
            "n_cycles_per_m": self.n,
            "wavelength_m": self.wavelength_m,
            "psd_m3": [self.S[0, 0].real, self.S[1, 1].real],
            "coherence": self.coherence,
            "coherence_function_real": cf.real,
            "cross_phase_deg": np.degrees(np.angle(self.S[0, 1])),
        })

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_iso8608(
        cls,
        gd_n0: float,
        n: np.ndarray,
        *,
        track_width_m: float,
        waviness: float = iso_8608.W_CLASSIFICATION,
        coherence: Callable[[np.ndarray], np.ndarray] | None = None,
    ) -> TwoTrackSpectrum:
        """Model spectrum: both tracks ISO 8608 ``Gd(n0)(n/n0)^-w``, cross-spectrum
        ``γ(n) Gd(n)`` with the isotropic ``γ`` for ``track_width_m`` (or ``coherence(n)``).

        Parameters
        ----------
        gd_n0
            ``Gd(n0)``, m³ (e.g. ``iso_8608.gd_n0_of_class("C")``).
        n
            Spatial frequencies, cycles/m (> 0).
        track_width_m
            Distance between the wheel paths, m.
        waviness
            ISO 8608 exponent ``w``.
        coherence
            Optional real coherence function of ``n`` replacing the isotropic model.
        """
        n = np.asarray(n, dtype=float)
        if n.ndim != 1 or np.any(n <= 0):
            raise ParameterError("n", "spatial frequencies must be a 1-D array of values > 0 cycles/m")
        g = iso_8608.gd(n, gd_n0, waviness=waviness)
        gam = (isotropic_coherence(n, track_width_m, waviness=waviness) if coherence is None
               else np.broadcast_to(np.asarray(coherence(n), dtype=float), n.shape))
        S = np.empty((2, 2, n.size), dtype=complex)
        S[0, 0] = S[1, 1] = g
        S[0, 1] = S[1, 0] = gam * g
        name = "isotropic" if coherence is None else "given coherence"
        return cls(n, S, ("left", "right"), f"ISO 8608 Gd(n0)={gd_n0:g} m³, w={waviness:g}, {name}")

    __repr__ = concise_repr

    def to_frame(self) -> Any:
        """:class:`pandas.DataFrame`, one row per spatial frequency: ``n_cycles_per_m``,
        ``wavelength_m``, the PSD of both tracks (m³), ``coherence`` and ``cross_phase_deg``."""
        a, b = self.track_names
        return table_frame({"n_cycles_per_m": self.n, "wavelength_m": self.wavelength_m,
                            f"psd_{a}_m3": self.S[0, 0].real, f"psd_{b}_m3": self.S[1, 1].real,
                            "coherence": self.coherence,
                            "cross_phase_deg": np.degrees(np.angle(self.S[0, 1]))})


def two_track_spectrum(
    profile: Profile,
    *,
    tracks: Sequence[str | int] = (0, 1),
    segment_length_m: float | None = None,
    detrend: str = "linear",
) -> TwoTrackSpectrum:
    """Auto- and cross-spectra and coherence of two tracks of a measured profile.

    Welch's method in space (Hann window, 50 % overlap) via :func:`scipy.signal.csd`.

    Parameters
    ----------
    profile
        A profile with at least two tracks on the same grid.
    tracks
        The two tracks (names or indices), left first.
    segment_length_m
        Welch segment length, m (default: an eighth of the profile, at least 64 samples);
        the longest wavelength resolved is about the segment length.
    detrend
        Per-segment detrend (``"linear"``, ``"constant"``).

    Returns
    -------
    TwoTrackSpectrum
        Frequencies from ``1/segment`` to the Nyquist frequency ``1/(2 dx)`` (the zero
        frequency is dropped).
    """
    if len(tracks) != 2:
        raise ParameterError("tracks", f"need exactly two tracks, got {len(tracks)}")
    ia, ib = (profile.track_index(t) for t in tracks)
    if ia == ib:
        raise ParameterError("tracks", "the two tracks must differ")
    za, zb = profile.elevation[ia], profile.elevation[ib]
    if not (np.all(np.isfinite(za)) and np.all(np.isfinite(zb))):
        raise AnalysisError(f"profile {profile.name!r} has missing elevations; fill or crop them first")
    nseg = (max(64, profile.n_samples // 8) if segment_length_m is None
            else round(float(segment_length_m) / profile.dx))
    if nseg < 8 or nseg > profile.n_samples:
        raise ParameterError(
            "segment_length_m", f"segment of {nseg} samples does not fit a profile of {profile.n_samples}")
    fs = 1.0 / profile.dx
    kw = dict(fs=fs, window="hann", nperseg=nseg, noverlap=nseg // 2, detrend=detrend)
    n, s_aa = scipy.signal.csd(za, za, **kw)
    _, s_bb = scipy.signal.csd(zb, zb, **kw)
    _, s_ba = scipy.signal.csd(zb, za, **kw)  # scipy: E[Zb* Za] = E[Za Zb*] = S_ab here
    keep = n > 0
    S = np.empty((2, 2, int(keep.sum())), dtype=complex)
    S[0, 0], S[1, 1] = s_aa[keep].real, s_bb[keep].real
    S[0, 1] = s_ba[keep]
    S[1, 0] = np.conj(s_ba[keep])
    count = 1 + (profile.n_samples - nseg) // (nseg - nseg // 2)
    names = (profile.track_names[ia], profile.track_names[ib])
    return TwoTrackSpectrum(n[keep], S, names, "profile", count)


# ---------------------------------------------------------------------------- generator
def generate_two_track(
    length_m: float,
    dx: float,
    gd_n0: float,
    *,
    waviness: float = iso_8608.W_CLASSIFICATION,
    track_width_m: float | None = None,
    coherence: Callable[[np.ndarray], np.ndarray] | float | None = None,
    band: tuple[float, float] = (0.01, 10.0),
    seed: int | None = None,
    name: str = "",
) -> tuple[Profile, TwoTrackSpectrum]:
    """Two correlated ISO 8608 tracks with a given left/right coherence function.

    Spectral synthesis on the FFT grid ``n_k = k / length`` inside ``band``: the left
    track is ``Σ A_k cos(2π n_k x + φ_k)`` with ``A_k = √(2 Gd(n_k) Δn)`` and random
    phases; the right track is ``Σ A_k [γ_k cos(2π n_k x + φ_k) + √(1 − γ_k²) cos(2π n_k x + ψ_k)]``
    with independent phases ``ψ_k``, so both tracks have the PSD ``Gd`` and the expected
    cross-spectrum ``γ Gd`` (real coherence function γ in [−1, 1]).

    Parameters
    ----------
    length_m, dx
        Length and spacing, m.
    gd_n0, waviness
        ISO 8608 level ``Gd(n0)`` (m³) and exponent ``w``.
    track_width_m
        Use the isotropic coherence for this track width, m ...
    coherence
        ... or a real coherence function of ``n`` (callable) or a constant.
    band
        Spatial band ``(n1, n2)``, cycles/m (``n2`` at most the Nyquist ``1/(2 dx)``).
    seed
        Random seed (NumPy ``default_rng``).
    name
        Profile name.

    Returns
    -------
    (Profile, TwoTrackSpectrum)
        The profile (tracks ``left``, ``right``) and the model spectrum on the synthesis
        grid (``Δn = 1/length``), against which spectral results compare exactly.
    """
    N = round(float(length_m) / float(dx))
    if N < 16:
        raise ParameterError("length_m", "the profile needs at least 16 samples")
    n1, n2 = float(band[0]), float(band[1])
    if not 0 < n1 < n2 <= 0.5 / dx * (1 + 1e-12):
        raise ParameterError("band", f"need 0 < n1 < n2 <= {0.5 / dx:g} cycles/m, got {band!r}")
    L = N * dx
    k = np.arange(N // 2 + 1)
    nk = k / L
    sel = (nk >= n1) & (nk <= n2) & (k > 0)
    n = nk[sel]
    if coherence is None and track_width_m is None:
        raise ParameterError("coherence", "give track_width_m (isotropic model) or coherence")
    if coherence is None:
        gam = isotropic_coherence(n, float(track_width_m), waviness=waviness)  # type: ignore[arg-type]
    elif callable(coherence):
        gam = np.broadcast_to(np.asarray(coherence(n), dtype=float), n.shape)
    else:
        gam = np.full(n.shape, float(coherence))
    if np.any(np.abs(gam) > 1):
        raise ParameterError("coherence", "a coherence function must lie in [-1, 1]")
    rng = np.random.default_rng(seed)
    A = np.sqrt(2 * iso_8608.gd(n, gd_n0, waviness=waviness) / L)
    phi = np.exp(2j * np.pi * rng.random(n.size))
    psi = np.exp(2j * np.pi * rng.random(n.size))
    cl = np.zeros(k.size, dtype=complex)
    cr = np.zeros(k.size, dtype=complex)
    cl[sel] = A * phi
    cr[sel] = A * (gam * phi + np.sqrt(1 - gam**2) * psi)
    # irfft(c) = (1/N) Σ ... ; a cosine of amplitude A at bin k needs coefficient A N / 2
    left = np.fft.irfft(cl * N / 2, n=N)
    right = np.fft.irfft(cr * N / 2, n=N)
    prof = Profile.from_arrays(np.vstack([left, right]), dx, track_names=("left", "right"),
                               name=name or "two-track ISO 8608", metadata={"seed": seed, "gd_n0": gd_n0})
    S = np.empty((2, 2, n.size), dtype=complex)
    g = iso_8608.gd(n, gd_n0, waviness=waviness)
    S[0, 0] = S[1, 1] = g
    S[0, 1] = S[1, 0] = gam * g
    return prof, TwoTrackSpectrum(n, S, ("left", "right"), "generator")
