"""Synthetic road profiles: ISO 8608 random roads and deterministic features on top.

Random road (:func:`iso8608_profile`)
------------------------------------
The profile is a sum of cosines on the FFT grid of the profile itself,

    z(x_j) = Σ_k A_k cos(2π n_k x_j + φ_k),   n_k = k / (N·dx),  x_j = j·dx,

with random phases ``φ_k`` uniform on [0, 2π) drawn from a seeded
:class:`numpy.random.Generator`, and *deterministic* amplitudes

    A_k = sqrt(2 ∫_{bin k} Gd(n) dn)  ≈  sqrt(2 Gd(n_k) Δn),   Δn = 1/(N·dx),

where bin ``k`` is ``[n_k - Δn/2, n_k + Δn/2]`` clipped to the band and
``Gd(n) = Gd(n0)(n/n0)^-w`` (ISO 8608, :mod:`roadvib.standards.iso_8608`). The power of
each bin is integrated exactly (closed form of the power law) rather than taken at the
bin centre, so that the variance of the profile over its length equals
``∫ Gd dn`` over the band exactly (orthogonality of the cosines on the grid), also at
the lowest bins where ``n^-w`` changes fastest. The sum is evaluated with one inverse
real FFT: O(N log N). With deterministic amplitudes the periodogram of the profile is
exactly the target; the randomness is only in the phases (a standard choice for road
simulation, e.g. Cebon 1999 §4; Andrén 2006).

Features
--------
:func:`add_undulation` (a sinusoid over a chainage range with cosine-tapered ends),
:func:`add_bump` (raised-cosine bump or, negative, dip; or a flat-bottom pothole).
:func:`paper_undulating_road` rebuilds the undulating road of Barbosa (2012).

References
----------
.. [1] ISO 8608:2016, Mechanical vibration — Road surface profiles — Reporting of measured data.
.. [2] Cebon, D. (1999), Handbook of Vehicle-Road Interaction, Swets & Zeitlinger, ch. 4.
.. [3] Andrén, P. (2006), Power spectral density approximations of longitudinal road
       profiles, Int. J. Vehicle Design 40(1/2/3), 2–14.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from roadvib.errors import ParameterError
from roadvib.limits import check_allocation
from roadvib.profile import Profile
from roadvib.standards.iso_8608 import N0, W_CLASSIFICATION, gd_n0_of_class
from roadvib.vocab import BumpShape

__all__ = [
    "add_bump",
    "add_undulation",
    "band_power",
    "iso8608_elevation",
    "iso8608_profile",
    "paper_undulating_road",
]


def _rng(seed: int | np.random.Generator | None) -> np.random.Generator:
    if isinstance(seed, np.random.Generator):
        return seed
    if seed is not None and (not isinstance(seed, int | np.integer) or seed < 0):
        raise ParameterError("seed", f"must be a non-negative integer, got {seed!r}")
    return np.random.default_rng(seed)


def band_power(n_lo: np.ndarray | float, n_hi: np.ndarray | float, gd_n0: float,
               waviness: float = W_CLASSIFICATION, n0: float = N0) -> np.ndarray:
    """``∫ Gd(n) dn`` from ``n_lo`` to ``n_hi`` (cycles/m) for the ISO 8608 power law, m².

    Closed form: ``Gd(n0) n0^w (n_hi^(1-w) - n_lo^(1-w)) / (1-w)``, or
    ``Gd(n0) n0 ln(n_hi/n_lo)`` for ``w = 1``.
    """
    lo = np.asarray(n_lo, dtype=float)
    hi = np.asarray(n_hi, dtype=float)
    c = gd_n0 * n0**waviness
    if abs(waviness - 1.0) < 1e-12:
        return c * np.log(hi / lo)
    e = 1.0 - waviness
    return c * (hi**e - lo**e) / e


def iso8608_elevation(
    n_samples: int,
    dx: float,
    gd_n0: float,
    *,
    waviness: float = W_CLASSIFICATION,
    band: tuple[float | None, float | None] = (None, None),
    rng: np.random.Generator,
) -> np.ndarray:
    """Elevation array (m) of an ISO 8608 random road: the kernel of :func:`iso8608_profile`.

    Parameters
    ----------
    n_samples
        Number of samples N.
    dx
        Spacing, m.
    gd_n0
        ``Gd(n0)``, m³.
    waviness
        Exponent ``w``.
    band
        ``(n_min, n_max)`` cycles/m; ``None`` = lowest bin ``1/(N dx)`` / just below Nyquist.
    rng
        Source of the random phases.
    """
    n = int(n_samples)
    dn = 1.0 / (n * dx)
    kmax = (n - 1) // 2  # highest bin below Nyquist (the Nyquist bin has no phase freedom)
    lo_b = band[0] if band[0] is not None else 0.5 * dn
    hi_b = band[1] if band[1] is not None else (kmax + 0.5) * dn
    # bin k covers [(k - 1/2) dn, (k + 1/2) dn] clipped to the band; the power law is
    # integrated exactly through its antiderivative evaluated once per bin edge
    edges = np.clip((np.arange(kmax + 1, dtype=float) + 0.5) * dn, lo_b, hi_b)
    edges[0] = max(lo_b, 0.5 * dn)
    edges = np.maximum(edges, edges[0])
    c = gd_n0 * N0**waviness
    if abs(waviness - 1.0) < 1e-12:
        anti = np.log(edges)
    elif abs(waviness - 2.0) < 1e-12:
        anti = -1.0 / edges
    else:
        e = 1.0 - waviness
        anti = edges**e / e
    del edges
    amp = np.diff(anti)
    del anti
    np.maximum(amp, 0.0, out=amp)
    amp *= 2.0 * c
    np.sqrt(amp, out=amp)
    amp *= 0.5 * n  # irfft(X)[j] = (1/N)(X_0 + 2 Re Σ X_k e^{2πikj/N}) below Nyquist
    phase = rng.uniform(0.0, 2.0 * np.pi, kmax)
    spec = np.zeros(n // 2 + 1, dtype=complex)
    view = spec[1 : kmax + 1]
    view.real = np.cos(phase)
    view.imag = np.sin(phase)
    del phase
    view *= amp
    del amp
    from scipy.fft import irfft

    return irfft(spec, n=n, workers=-1)


def iso8608_profile(
    length: float,
    dx: float,
    *,
    iso_class: str | None = None,
    gd_n0: float | None = None,
    waviness: float = W_CLASSIFICATION,
    band: tuple[float | None, float | None] | None = None,
    seed: int | np.random.Generator | None = None,
    start: float = 0.0,
    track_name: str = "left",
    name: str | None = None,
) -> Profile:
    """Random road profile with the ISO 8608 displacement PSD ``Gd(n0)(n/n0)^-w``.

    Parameters
    ----------
    length
        Profile length, m (the profile has ``round(length/dx) + 1`` samples).
    dx
        Spacing, m.
    iso_class
        ISO 8608 class ``"A"`` … ``"H"``: ``Gd(n0)`` = the class geometric mean.
    gd_n0
        ``Gd(n0)`` in m³ instead of a class.
    waviness
        Exponent ``w`` (2 for the ISO classes).
    band
        ``(n_min, n_max)`` spatial-frequency band, cycles/m (either may be ``None``);
        outside it the PSD is zero. Default: all bins from ``1/length`` to Nyquist.
    seed
        Integer seed or :class:`numpy.random.Generator` for the phases (same seed, same road).
    start
        First chainage, m.
    track_name, name
        Names of the track and of the profile.

    Returns
    -------
    Profile
        One track; ``metadata`` records the generator parameters.

    Notes
    -----
    Method in the module docstring: deterministic amplitudes, random phases, one inverse
    FFT. The variance over the profile equals ``∫ Gd dn`` over the band. Two correlated
    wheel tracks (a coherence function) are not implemented yet.

    Examples
    --------
    >>> p = iso8608_profile(200.0, 0.05, iso_class="C", seed=1)
    >>> p.n_samples
    4001
    """
    if (iso_class is None) == (gd_n0 is None):
        raise ParameterError("iso_class", "give exactly one of iso_class or gd_n0")
    g = gd_n0_of_class(iso_class) if iso_class is not None else float(gd_n0)  # type: ignore[arg-type]
    if not (np.isfinite(g) and g > 0):
        raise ParameterError("gd_n0", f"must be > 0 m^3, got {gd_n0!r}")
    if not (np.isfinite(dx) and dx > 0):
        raise ParameterError("dx", f"must be > 0 m, got {dx!r}")
    if not (np.isfinite(length) and length >= 2 * dx):
        raise ParameterError("length", f"must be at least 2 dx, got {length!r} m")
    if not (np.isfinite(waviness) and 0 <= waviness <= 5):
        raise ParameterError("waviness", f"must be within 0 … 5, got {waviness!r}")
    if iso_class is not None and abs(waviness - W_CLASSIFICATION) > 1e-12:
        raise ParameterError(
            "waviness", f"the ISO 8608 classes are defined for w = {W_CLASSIFICATION:g}, got "
            f"{waviness!r} with class {iso_class!r}; give gd_n0 (CLI --gd-n0) for another waviness")
    n_float = length / dx + 1
    check_allocation(n_float, 40.0, parameter="length", what=f"samples at dx = {dx:g} m",
                     hint="a coarser spacing (dx, CLI --dx) or a shorter road")
    n = round(length / dx) + 1
    lo, hi = (None, None) if band is None else band
    nyq = 0.5 / dx
    if lo is not None and not (np.isfinite(lo) and lo > 0):
        raise ParameterError("band", f"lower limit must be > 0 cycles/m, got {lo!r}")
    if hi is not None and not (np.isfinite(hi) and hi > 0):
        raise ParameterError("band", f"upper limit must be > 0 cycles/m, got {hi!r}")
    if lo is not None and hi is not None and hi <= lo:
        raise ParameterError("band", f"upper limit {hi} must exceed the lower {lo} cycles/m")
    if lo is not None and lo >= nyq:
        raise ParameterError("band", f"lower limit {lo} cycles/m is above Nyquist {nyq:g}")
    z = iso8608_elevation(n, dx, g, waviness=waviness, band=(lo, hi), rng=_rng(seed))
    meta: dict[str, Any] = {
        "generator": "iso8608",
        "iso_class": iso_class.upper() if iso_class else None,
        "gd_n0_m3": g,
        "n0_cycles_per_m": N0,
        "waviness": waviness,
        "band_cycles_per_m": (lo, hi),
        "seed": seed if isinstance(seed, int | None) else "Generator",
        "method": "deterministic amplitudes sqrt(2·∫bin Gd dn), random phases, inverse FFT",
    }
    label = name if name is not None else f"ISO 8608 {'class ' + iso_class.upper() if iso_class else f'Gd(n0)={g:g}'}"
    return Profile.from_arrays(z, dx, start=start, track_names=[track_name], name=label,
                               metadata=meta)


def _track_rows(profile: Profile, track: str | int | None) -> list[int]:
    return list(range(profile.n_tracks)) if track is None else [profile.track_index(track)]


def add_undulation(
    profile: Profile,
    *,
    amplitude: float,
    wavelength: float,
    start: float,
    end: float,
    taper: float | None = None,
    phase: float = 0.0,
    track: str | int | None = None,
) -> Profile:
    """Add a sinusoidal undulation over a chainage range, with cosine-tapered ends.

    ``Δz(x) = amplitude · w(x) · sin(2π (x - start)/wavelength + phase)`` for
    ``start ≤ x ≤ end``, zero elsewhere; ``w`` rises from 0 to 1 as ``½(1 - cos(π s/taper))``
    over the first ``taper`` metres (``s`` the distance from the range end) and falls
    likewise over the last ones.

    Parameters
    ----------
    profile
        Profile to add to.
    amplitude
        Half the peak-to-peak height, m.
    wavelength
        m.
    start, end
        Chainage range, m.
    taper
        Length of each tapered end, m (default half a wavelength; 0 for abrupt ends).
    phase
        Phase at ``start``, rad.
    track
        Track to modify (default all).
    """
    if not (np.isfinite(wavelength) and wavelength > 0):
        raise ParameterError("wavelength", f"must be > 0 m, got {wavelength!r}")
    if not end > start:
        raise ParameterError("end", f"undulation range end {end} m must exceed start {start} m")
    if not (np.isfinite(amplitude) and np.isfinite(phase)):
        raise ParameterError("amplitude", f"amplitude and phase must be finite, got {amplitude!r}, {phase!r}")
    if end <= profile.start or start >= profile.end:
        raise ParameterError(
            "undulation", f"range {start:g} … {end:g} m is outside the profile "
            f"({profile.start:g} … {profile.end:g} m)")
    t = 0.5 * wavelength if taper is None else float(taper)
    if not (t >= 0 and 2 * t <= end - start + 1e-12):
        raise ParameterError("taper", f"must be within 0 … half the range ({(end - start) / 2:g} m)")
    x = profile.distance
    inside = (x >= start) & (x <= end)
    s = np.minimum(x - start, end - x)
    w = np.ones_like(x) if t == 0 else np.where(s < t, 0.5 * (1 - np.cos(np.pi * np.clip(s, 0, t) / t)), 1.0)
    dz = np.where(inside, amplitude * w * np.sin(2 * np.pi * (x - start) / wavelength + phase), 0.0)
    z = np.array(profile.elevation)
    for i in _track_rows(profile, track):
        z[i] += dz
    meta = dict(profile.metadata)
    meta.setdefault("features", [])
    meta["features"] = [*meta["features"], {"undulation": {
        "amplitude_m": amplitude, "wavelength_m": wavelength, "start_m": start, "end_m": end,
        "taper_m": t, "phase_rad": phase}}]
    return profile.with_elevation(z, metadata=meta)


def add_bump(
    profile: Profile,
    *,
    chainage: float,
    height: float,
    length: float,
    shape: BumpShape = "cosine",
    track: str | int | None = None,
) -> Profile:
    """Add an isolated bump (``height > 0``) or pothole/dip (``height < 0``).

    ``"cosine"``: ``Δz = height · ½(1 - cos(2π (x - x0)/length))`` on
    ``x0 = chainage - length/2 … chainage + length/2`` (a smooth speed bump or dip).
    ``"box"``: ``Δz = height`` on that range (a pothole with vertical edges).

    Parameters
    ----------
    profile
        Profile to add to.
    chainage
        Centre of the feature, m.
    height
        Peak height, m (negative for a pothole).
    length
        Length along the road, m.
    shape
        ``"cosine"`` or ``"box"``.
    track
        Track to modify (default all).
    """
    if not (np.isfinite(length) and length > 0):
        raise ParameterError("length", f"must be > 0 m, got {length!r}")
    if not np.isfinite(height):
        raise ParameterError("height", f"must be finite, got {height!r}")
    if not (np.isfinite(chainage) and profile.start <= chainage <= profile.end):
        raise ParameterError(
            "bump", f"centre {chainage!r} m is outside the profile "
            f"({profile.start:g} … {profile.end:g} m)")
    x = profile.distance
    x0 = chainage - 0.5 * length
    inside = (x >= x0) & (x <= x0 + length)
    if shape == "cosine":
        dz = np.where(inside, height * 0.5 * (1 - np.cos(2 * np.pi * (x - x0) / length)), 0.0)
    elif shape == "box":
        dz = np.where(inside, float(height), 0.0)
    else:
        raise ParameterError("shape", f"unknown bump shape {shape!r} (cosine, box)")
    z = np.array(profile.elevation)
    for i in _track_rows(profile, track):
        z[i] += dz
    meta = dict(profile.metadata)
    meta["features"] = [*meta.get("features", []), {"bump": {
        "chainage_m": chainage, "height_m": height, "length_m": length, "shape": shape}}]
    return profile.with_elevation(z, metadata=meta)


def paper_undulating_road(
    seed: int | np.random.Generator | None = 0,
    *,
    dx: float = 0.05,
    iso_class: str = "A",
    amplitude: float = 0.005,
    wavelength: float = 34.0,
) -> Profile:
    """The undulating road of Barbosa (2012): 500 m, ISO 8608 class A, with a periodic
    undulation about 10 mm high and about 34 m long between chainage 100 and 300 m.

    The paper gives the height ("about 10 mm") and dominant wavelength (about 34 m) only
    approximately; we take peak-to-peak 10 mm, i.e. ``amplitude = 5 mm``, wavelength 34 m,
    ends tapered over half a wavelength (17 m), on a class A background (``Gd(n0)`` =
    16e-6 m³, ``w = 2``) over all wavelengths the 500 m road supports.

    Parameters
    ----------
    seed
        Seed of the background phases.
    dx
        Spacing, m (default 0.05 m: 10 001 samples).
    iso_class, amplitude, wavelength
        Background class, undulation amplitude (m) and wavelength (m).

    Returns
    -------
    Profile
        One track ``left``; ``metadata["features"]`` records the undulation.
    """
    base = iso8608_profile(500.0, dx, iso_class=iso_class, seed=seed,
                           name="paper undulating road (Barbosa 2012)")
    return add_undulation(base, amplitude=amplitude, wavelength=wavelength, start=100.0,
                          end=300.0)
