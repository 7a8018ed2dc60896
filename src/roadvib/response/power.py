"""The spectral power kernel: output PSDs and band-limited RMS of a vehicle from its FRF
per road input and the road's cross-spectral matrix at the wheel tracks.

Every spectral result of roadvib (:func:`roadvib.response.spectral.response`, the ISO
2631-1 comfort of :func:`roadvib.response.comfort.spectral_comfort`, the tuning criterion of
:mod:`roadvib.decisions.tuning_problem`, and through them ``analyze`` and the batch) goes
through the two functions here (docs/method.md §3, "The power kernel"):

- :func:`output_spectra`: ``G_y(f; V) = Σ_a Σ_b H_a(f, V) S_ab(f; V) H_b(f, V)*`` with
  ``H_a = Σ_{j on track a} Y_j(f) e^{−iω x_j/V}`` (:attr:`roadvib.vehicle.frf.FRF.by_track`);
- :func:`band_rms`: ``σ = √(Σ_i w_i(V) |W(f_i)|² G_y(f_i; V))`` with the weights ``w`` of
  the trapezoidal rule clipped at the band edges (:func:`clipped_trapezoid_weights`, the one
  quadrature), evaluated without forming the speed × frequency grid
  (:func:`roadvib.vehicle.kernels.weighted_power`, its numba/BLAS back end).

The road input ``road_csd`` is, at the FRF's frequencies:

- a one-sided temporal PSD ``S(f; V)`` (m²/Hz), ``(f,)`` or ``(V, f)``: every wheel track
  sees a road of that PSD and different tracks are uncorrelated (for a one-track vehicle,
  the usual ``|H|² S``);
- or the complex track cross-spectral matrix ``S_ab(f; V) = E[Z_a Z_b*]`` (m²/Hz),
  ``(g, g, f)`` or ``(g, g, V, f)``, Hermitian in ``a, b``, for identical tracks
  (``S_ab = S``), independent ones (``S_ab = δ_ab S``), a coherence model
  (``S_01 = γ √(S_00 S_11)``) or measured spectra
  (:meth:`roadvib.road.input_spectrum.TrackInputs.cross_psd`).

References
----------
.. [1] Newland, D. E. (1993). An Introduction to Random Vibrations, Spectral and Wavelet
       Analysis, 3rd ed., ch. 7 (response of linear systems to several inputs).
.. [2] Barbosa, R. S. (2012). Vehicle dynamic response due to pavement roughness.
       J. Braz. Soc. Mech. Sci. & Eng., §4–5 (eqs. 18–20, corrected in docs/method.md §3).
"""

from __future__ import annotations

import numpy as np

from roadvib.errors import ParameterError
from roadvib.vehicle.frf import FRF

__all__ = ["band_rms", "clipped_trapezoid_weights", "output_spectra"]


def clipped_trapezoid_weights(f: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Quadrature weights of the trapezoidal rule clipped at band edges.

    Parameters
    ----------
    f
        Increasing grid ``(f,)`` (Hz, or any unit).
    lo, hi
        Lower and upper integration limits ``(V,)``, in the unit of ``f``.

    Returns
    -------
    numpy.ndarray
        Weights ``w[V, i]`` with ``Σ_i w g(f_i) = ∫_{lo_V}^{hi_V} ĝ df`` exactly for the
        piecewise-linear interpolant ``ĝ`` of ``g`` on the grid ``f`` (zero outside it);
        with ``lo = f[0]``, ``hi = f[-1]`` the plain trapezoidal rule.
    """
    a, b = f[:-1][None, :], f[1:][None, :]
    h = b - a
    s = np.clip(lo[:, None], a, b)
    t = np.clip(hi[:, None], a, b)
    w_left = ((b - s) ** 2 - (b - t) ** 2) / (2 * h)
    w_right = ((t - a) ** 2 - (s - a) ** 2) / (2 * h)
    w = np.zeros((lo.size, f.size))
    w[:, :-1] += w_left
    w[:, 1:] += w_right
    return w


def _road_input(frf: FRF, road_csd: np.ndarray) -> tuple[np.ndarray | None, np.ndarray | None]:
    """``(S, None)`` with a PSD ``(V, f)`` or ``(None, C)`` with a track cross-spectral
    matrix ``(g, g, V, f)`` (``g`` the FRF's tracks), checked against the FRF's grid."""
    a = np.asarray(road_csd)
    nf, nv, g = frf.frequency_hz.size, frf.speeds_m_s.size, frf.n_tracks
    if a.ndim in (1, 2):
        if np.iscomplexobj(a):
            raise ParameterError("road_csd", "a road PSD must be real (give a (g, g, …) matrix for cross-spectra)")
        S = a[None, :] if a.ndim == 1 else a
        if S.shape[-1] != nf or S.shape[0] not in (1, nv):
            raise ParameterError("road_csd", f"PSD of shape {a.shape} does not match {nv} speed(s) x {nf} frequencies")
        return np.asarray(S, dtype=float), None
    if a.ndim in (3, 4) and a.shape[0] == a.shape[1]:
        C = a[:, :, None, :] if a.ndim == 3 else a
        if C.shape[0] < g:
            raise ParameterError("road_csd", f"cross-spectral matrix of {C.shape[0]} track(s) for a vehicle on {g}")
        if C.shape[-1] != nf or C.shape[2] not in (1, nv):
            raise ParameterError("road_csd", f"matrix of shape {a.shape} does not match {nv} speed(s) x {nf} frequencies")
        return None, C[:g, :g]
    raise ParameterError("road_csd", f"need a PSD (f,), (V, f) or a track matrix (g, g, [V,] f), got shape {a.shape}")


def output_spectra(frf: FRF, road_csd: np.ndarray) -> np.ndarray:
    """One-sided PSD of each output of a vehicle on a road.

    Parameters
    ----------
    frf
        The vehicle's FRF per road input (:meth:`roadvib.vehicle.base.VehicleModel.frf`,
        :meth:`~roadvib.vehicle.frf.FRF.from_model`): receptances ``Y_j`` ``(..., o, m, f)``,
        input delays ``x_j`` (m) and wheel tracks ``t_j``, at speeds ``V`` (m/s).
    road_csd
        Road input at the FRF's frequencies, m²/Hz (module notes): a PSD ``S`` ``(f,)`` or
        ``(V, f)`` (tracks uncorrelated), or the complex track cross-spectral matrix
        ``S_ab`` ``(g, g, f)`` or ``(g, g, V, f)``.

    Returns
    -------
    numpy.ndarray
        ``G_y(f; V)`` ``(..., o, V, f)``, in (output unit)²/Hz.

    Notes
    -----
    With ``H_a(f, V) = Σ_{j: t_j = a} Y_j(f) e^{−2πi f x_j/V}`` (the FRF summed over the
    inputs on track ``a`` with their delays),

    .. math:: G_y = Σ_a Σ_b \\mathrm{Re}(H_a S_{ab} H_b^*)
              = Σ_a |H_a|² S_{aa} + 2 Σ_{a<b} \\mathrm{Re}(H_a H_b^* S_{ab}),

    the per-input double sum ``Σ_j Σ_k H_j S_{t_j t_k} H_k*`` grouped by track (inputs on one
    track see the same road, delayed); for a PSD ``G_y = Σ_a |H_a|² S``. docs/method.md §3.
    """
    S, C = _road_input(frf, road_csd)
    H = frf.by_track  # (g, ..., o, V, f)
    out = np.zeros(H.shape[1:])
    if C is None:
        assert S is not None
        for a in range(H.shape[0]):
            out += H[a].real**2 + H[a].imag**2
        return out * S
    for a in range(H.shape[0]):
        out += (H[a].real**2 + H[a].imag**2) * C[a, a].real
        for b in range(a + 1, H.shape[0]):
            out += 2 * (H[a] * np.conj(H[b]) * C[a, b]).real
    return out


def band_rms(
    frf: FRF,
    road_csd: np.ndarray,
    band_hz: tuple[np.ndarray | float, np.ndarray | float] | None = None,
    *,
    weighting: np.ndarray | None = None,
) -> np.ndarray:
    """Band-limited RMS of each output of a vehicle on a road at each speed.

    Parameters
    ----------
    frf, road_csd
        As :func:`output_spectra`.
    band_hz
        Integration limits ``(lo, hi)``, Hz, each a number or one per speed ``(V,)`` (e.g.
        ``(V n1, V n2)`` for a spatial band ``[n1, n2]`` in cycles/m); default the FRF's
        whole grid ``(f[0], f[-1])`` (the plain trapezoidal rule).
    weighting
        Optional squared frequency weighting ``|W(f)|²`` on the FRF's grid ``(f,)`` (e.g.
        ISO 2631-1 Wk: then the result is the weighted RMS ``a_w``).

    Returns
    -------
    numpy.ndarray
        ``σ`` ``(..., o, V)``, in each output's unit.

    Notes
    -----
    ``σ² = ∫_lo^hi |W(f)|² G_y(f; V) df ≈ Σ_i w_i(V) |W(f_i)|² G_y(f_i; V)`` with ``G_y`` of
    :func:`output_spectra` and the clipped trapezoid weights ``w`` of
    :func:`clipped_trapezoid_weights` (exact for an integrand linear between grid points);
    the sum is expanded over input pairs, ``Σ_jk Re(Y_j Y_k* Σ_i w_i S_{t_j t_k} e^{−iω(x_j−x_k)/V})``,
    so a speed sweep is a few matrix products (:func:`roadvib.vehicle.kernels.weighted_power`).
    Tracks given one PSD are uncorrelated. docs/method.md §3.
    """
    from roadvib.vehicle import kernels  # numba: imported where used

    S, C = _road_input(frf, road_csd)
    f, v = frf.frequency_hz, frf.speeds_m_s
    lo, hi = (f[0], f[-1]) if band_hz is None else band_hz
    lo_v = np.broadcast_to(np.asarray(lo, dtype=float), v.shape)
    hi_v = np.broadcast_to(np.asarray(hi, dtype=float), v.shape)
    wq = clipped_trapezoid_weights(f, lo_v, hi_v)  # (V, f)
    w2 = None
    if weighting is not None:
        w2 = np.asarray(weighting, dtype=float)
        if w2.shape != f.shape:
            raise ParameterError("weighting", f"|W(f)|² of shape {w2.shape} for {f.size} frequencies")
    Y = np.moveaxis(frf.receptance, -1, -3)  # (..., f, o, m)
    if frf.kind == "inertance":
        Y = Y * (frf.omega**2)[:, None, None]
    w, x, groups = frf.omega, frf.input_offsets_m, frf.input_tracks
    if C is None:
        assert S is not None
        W = S * wq
        if w2 is not None:
            W = W * w2[None, :]
        ms = kernels.weighted_power(Y, w, x, v, W, input_groups=groups)
    else:
        CW = C * wq[None, None]
        if w2 is not None:
            CW = CW * w2
        ms = kernels.weighted_power(Y, w, x, v, None, input_groups=groups, cross_weights=CW)
    return np.sqrt(np.maximum(ms, 0.0))
