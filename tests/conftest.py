"""Shared test helpers: seeded test roads built independently of roadvib.profile.generate.

The roads are FFT syntheses from the ISO 8608 class PSD (random phases, seeded), so tests
of roadvib's own generators and estimators do not compare roadvib with itself. Each is a
fixture returning the builder function, so a test asks for ``iso_road`` or
``undulating_road`` and calls it with its own arguments.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
import scipy.signal

from roadvib.profile import Profile
from roadvib.standards import iso_8608


def _iso_road(iso_class: str, length: float, dx: float, seed: int, n_min: float = 0.002) -> np.ndarray:
    """Random-phase road with the class's geometric-mean PSD between n_min and Nyquist."""
    rng = np.random.default_rng(seed)
    n_samp = round(length / dx) + 1
    n = np.fft.rfftfreq(n_samp, dx)
    dn = 1.0 / (n_samp * dx)
    g = np.where(n >= n_min, iso_8608.gd(np.maximum(n, n_min), iso_8608.gd_n0_of_class(iso_class)), 0.0)
    amp = np.sqrt(2 * g * dn)  # one-sided PSD -> sinusoid amplitudes
    spec = amp * np.exp(1j * rng.uniform(0, 2 * np.pi, n.size)) * n_samp / 2
    return np.fft.irfft(spec, n=n_samp)


def _undulating_road(seed: int = 1, dx: float = 0.05, amplitude: float = 0.005,
                    wavelength: float = 34.0) -> Profile:
    """500 m class A road with a 34 m, 5 mm undulation (Tukey-tapered) between 100 and 300 m."""
    z = _iso_road("A", 500.0, dx, seed)
    x = np.arange(z.size) * dx
    m = (x >= 100) & (x <= 300)
    env = np.zeros_like(x)
    env[m] = scipy.signal.windows.tukey(int(m.sum()), 0.34)
    z = z + env * amplitude * np.sin(2 * np.pi * (x - 100) / wavelength)
    return Profile.from_arrays(z, dx, name="undulating")


@pytest.fixture
def iso_road() -> Callable[..., np.ndarray]:
    """``iso_road(iso_class, length, dx, seed, n_min=0.002)``: elevations (m) of a random-phase
    road with the class's geometric-mean PSD between ``n_min`` (cycles/m) and Nyquist."""
    return _iso_road


@pytest.fixture
def undulating_road() -> Callable[..., Profile]:
    """``undulating_road(seed=1, dx=0.05, amplitude=0.005, wavelength=34.0)``: a 500 m class A
    road with a tapered sinusoidal undulation (m) between chainages 100 and 300 m."""
    return _undulating_road
