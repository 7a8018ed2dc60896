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

Many independent roads (the segments of a file) are evaluated in one call with
``road_axes=k``: ``k`` leading road axes before one of these forms, e.g. PSDs ``(R, f)`` or
``(R, V, f)``, give results ``(R, ..., o, V)``; the FRF's pair products are formed once and
every road adds columns to the same matrix product (:func:`band_rms`).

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

__all__ = ["BandRms", "band_rms", "clipped_trapezoid_weights", "output_spectra"]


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


def _road_input(frf: FRF, road_csd: np.ndarray, road_axes: int
                ) -> tuple[tuple[int, ...], np.ndarray | None, np.ndarray | None]:
    """``(R, S, None)`` with a PSD ``(*R, V, f)`` or ``(R, None, C)`` with a track
    cross-spectral matrix ``(*R, g, g, V, f)`` (``g`` the FRF's tracks, ``V`` possibly 1),
    checked against the FRF's grid; ``R`` the shape of the ``road_axes`` leading road axes."""
    a = np.asarray(road_csd)
    if isinstance(road_axes, bool) or not isinstance(road_axes, (int, np.integer)) \
            or not 0 <= road_axes < max(a.ndim, 1):
        raise ParameterError("road_axes", f"need 0 <= road_axes < {a.ndim} (the input's dimensions), "
                             f"got {road_axes!r}")
    roads, one = a.shape[:road_axes], a.shape[road_axes:]  # one road's input
    nf, nv, g = frf.frequency_hz.size, frf.speeds_m_s.size, frf.n_tracks
    shape = f"{a.shape}" if not road_axes else f"{one} (after {road_axes} road axes)"
    if len(one) in (1, 2):
        if np.iscomplexobj(a):
            raise ParameterError("road_csd", "a road PSD must be real (give a (g, g, …) matrix for cross-spectra)")
        if one[-1] != nf or (len(one) == 2 and one[0] not in (1, nv)):
            raise ParameterError("road_csd", f"PSD of shape {shape} does not match {nv} speed(s) x {nf} frequencies")
        S = a.reshape(*roads, 1, nf) if len(one) == 1 else a
        return roads, np.asarray(S, dtype=float), None
    if len(one) in (3, 4) and one[0] == one[1]:
        if one[0] < g:
            raise ParameterError("road_csd", f"cross-spectral matrix of {one[0]} track(s) for a vehicle on {g}")
        if one[-1] != nf or (len(one) == 4 and one[2] not in (1, nv)):
            raise ParameterError("road_csd", f"matrix of shape {shape} does not match {nv} speed(s) x {nf} frequencies")
        C = a.reshape(*roads, *one[:2], 1, nf) if len(one) == 3 else a
        return roads, None, C[..., :g, :g, :, :]
    raise ParameterError("road_csd", f"need a PSD (f,), (V, f) or a track matrix (g, g, [V,] f), got shape {shape}")


def output_spectra(frf: FRF, road_csd: np.ndarray, *, road_axes: int = 0) -> np.ndarray:
    """One-sided PSD of each output of a vehicle on a road (or on many roads at once).

    Parameters
    ----------
    frf
        The vehicle's FRF per road input (:meth:`roadvib.vehicle.base.VehicleModel.frf`,
        :meth:`~roadvib.vehicle.frf.FRF.from_model`): receptances ``Y_j`` ``(..., o, m, f)``,
        input delays ``x_j`` (m) and wheel tracks ``t_j``, at speeds ``V`` (m/s).
    road_csd
        Road input at the FRF's frequencies, m²/Hz (module notes): a PSD ``S`` ``(f,)`` or
        ``(V, f)`` (tracks uncorrelated), or the complex track cross-spectral matrix
        ``S_ab`` ``(g, g, f)`` or ``(g, g, V, f)``; with ``road_axes = k``, ``k`` leading
        axes ``R`` of independent roads before one of these, e.g. ``(R, f)`` or
        ``(R, V, f)`` (the PSDs of the segments of a file).
    road_axes
        Number of leading road axes of ``road_csd`` (default 0: one road). Explicit because
        a shape alone cannot tell ``(R, f)`` from ``(V, f)``, or ``(R, V, f)`` from
        ``(g, g, f)``.

    Returns
    -------
    numpy.ndarray
        ``G_y(f; V)`` ``(*R, ..., o, V, f)``, in (output unit)²/Hz.

    Notes
    -----
    With ``H_a(f, V) = Σ_{j: t_j = a} Y_j(f) e^{−2πi f x_j/V}`` (the FRF summed over the
    inputs on track ``a`` with their delays),

    .. math:: G_y = Σ_a Σ_b \\mathrm{Re}(H_a S_{ab} H_b^*)
              = Σ_a |H_a|² S_{aa} + 2 Σ_{a<b} \\mathrm{Re}(H_a H_b^* S_{ab}),

    the per-input double sum ``Σ_j Σ_k H_j S_{t_j t_k} H_k*`` grouped by track (inputs on one
    track see the same road, delayed); for a PSD ``G_y = Σ_a |H_a|² S``. docs/method.md §3.
    """
    roads, S, C = _road_input(frf, road_csd, road_axes)
    H = frf.by_track  # (g, ..., o, V, f)
    ones = (1,) * (H.ndim - 3)  # the FRF's parameter-set and output axes

    def per_road(a: np.ndarray) -> np.ndarray:
        """``(*R, V|1, f)`` → ``(*R, 1, …, 1, V|1, f)``, against ``(..., o, V, f)``."""
        return a.reshape(*roads, *ones, *a.shape[-2:])

    if C is None:
        assert S is not None
        out = np.zeros(H.shape[1:])
        for a in range(H.shape[0]):
            out += H[a].real**2 + H[a].imag**2
        return out * per_road(S)
    out = np.zeros((*roads, *H.shape[1:]))
    for a in range(H.shape[0]):
        out += (H[a].real**2 + H[a].imag**2) * per_road(C[..., a, a, :, :].real)
        for b in range(a + 1, H.shape[0]):
            out += 2 * (H[a] * np.conj(H[b]) * per_road(C[..., a, b, :, :])).real
    return out


def band_rms(
    frf: FRF,
    road_csd: np.ndarray,
    band_hz: tuple[np.ndarray | float, np.ndarray | float] | None = None,
    *,
    weighting: np.ndarray | None = None,
    road_axes: int = 0,
) -> np.ndarray:
    """Band-limited RMS of each output of a vehicle on a road (or on many roads at once) at
    each speed.

    Parameters
    ----------
    frf, road_csd, road_axes
        As :func:`output_spectra`: the FRF, the road input (m²/Hz) and the number of its
        leading road axes ``R`` (e.g. ``road_axes=1`` with the PSDs of ``R`` segments,
        ``(R, f)`` or ``(R, V, f)``).
    band_hz
        Integration limits ``(lo, hi)``, Hz, each a number or one per speed ``(V,)`` (e.g.
        ``(V n1, V n2)`` for a spatial band ``[n1, n2]`` in cycles/m); default the FRF's
        whole grid ``(f[0], f[-1])`` (the plain trapezoidal rule). The same for every road.
    weighting
        Optional squared frequency weighting ``|W(f)|²`` on the FRF's grid ``(f,)`` (e.g.
        ISO 2631-1 Wk: then the result is the weighted RMS ``a_w``), or one per output
        ``(o, f)`` (e.g. the seat axes z with Wk and ry with We in one call; applied to the
        FRF's pair products instead of the road's weights: equal to the ``(f,)`` form output
        by output to round-off).

    Returns
    -------
    numpy.ndarray
        ``σ`` ``(*R, ..., o, V)``, in each output's unit.

    Notes
    -----
    ``σ² = ∫_lo^hi |W(f)|² G_y(f; V) df ≈ Σ_i w_i(V) |W(f_i)|² G_y(f_i; V)`` with ``G_y`` of
    :func:`output_spectra` and the clipped trapezoid weights ``w`` of
    :func:`clipped_trapezoid_weights` (exact for an integrand linear between grid points);
    the sum is expanded over input pairs, ``Σ_jk Re(Y_j Y_k* Σ_i w_i S_{t_j t_k} e^{−iω(x_j−x_k)/V})``,
    so a speed sweep is a few matrix products (:func:`roadvib.vehicle.kernels.weighted_power`);
    many roads share the pair products ``Y_j Y_k*`` and add columns to the same products
    (one call for all the segments of a file costs little more than one segment).
    Tracks given one PSD are uncorrelated. docs/method.md §3.
    """
    return BandRms(frf, band_hz, weighting=weighting)(road_csd, road_axes=road_axes)


class BandRms:
    """:func:`band_rms` prepared for one FRF, band and weighting, to be called with many
    roads one after the other (a batch: the segments of every file on the same grid).

    The quadrature weights, the FRF's pair products ``Y_j Y_k*`` and the delay phases are
    formed once (:class:`roadvib.vehicle.kernels.PowerPlan`, on the first call with a road
    PSD); each call then costs the road's weight blocks and one matrix product. Results are
    those of :func:`band_rms` bit for bit; :func:`band_rms` is this class called once.

    Parameters
    ----------
    frf, band_hz, weighting
        As :func:`band_rms`: the FRF (m/m, or its inertance), the integration limits (Hz,
        numbers or one per speed) and an optional squared weighting ``(f,)`` or ``(o, f)``.

    Examples
    --------
    >>> import numpy as np
    >>> from roadvib.vehicle import load_vehicle
    >>> from roadvib.vehicle.frf import FRF
    >>> car = load_vehicle("barbosa2012")
    >>> f = np.geomspace(0.5, 30.0, 400)
    >>> rms = BandRms(FRF.from_model(car, f, np.array([20.0, 30.0]), ["heave_acceleration"]))
    >>> [rms(np.full(f.size, s)).shape for s in (1e-5, 1e-4)]  # (outputs, speeds), m/s²
    [(1, 2), (1, 2)]
    """

    def __init__(self, frf: FRF, band_hz: tuple[np.ndarray | float, np.ndarray | float] | None = None,
                 *, weighting: np.ndarray | None = None) -> None:
        f, v = frf.frequency_hz, frf.speeds_m_s
        lo, hi = (f[0], f[-1]) if band_hz is None else band_hz
        lo_v = np.broadcast_to(np.asarray(lo, dtype=float), v.shape)
        hi_v = np.broadcast_to(np.asarray(hi, dtype=float), v.shape)
        self.frf = frf
        self.wq = clipped_trapezoid_weights(f, lo_v, hi_v)  # (V, f)
        self.w2 = self.w2_out = None
        if weighting is not None:
            w2 = np.asarray(weighting, dtype=float)
            if w2.shape == (len(frf.outputs), f.size):
                self.w2_out = w2
            elif w2.shape != f.shape:
                raise ParameterError("weighting", f"|W(f)|² of shape {w2.shape} for {f.size} frequencies "
                                     f"(or {len(frf.outputs)} outputs x {f.size})")
            else:
                self.w2 = w2
        Y = np.moveaxis(frf.receptance, -1, -3)  # (..., f, o, m)
        if frf.kind == "inertance":
            Y = Y * (frf.omega**2)[:, None, None]
        self.Y = Y
        self._plan: object | None = None

    def __call__(self, road_csd: np.ndarray, *, road_axes: int = 0) -> np.ndarray:
        """``σ`` ``(*R, ..., o, V)`` of the road input ``road_csd`` (m²/Hz, a PSD or a track
        cross-spectral matrix, with ``road_axes`` leading road axes), as :func:`band_rms`."""
        from roadvib.vehicle import kernels  # numba: imported where used

        frf = self.frf
        _, S, C = _road_input(frf, road_csd, road_axes)
        w, x, groups, v = frf.omega, frf.input_offsets_m, frf.input_tracks, frf.speeds_m_s
        if C is None:
            assert S is not None
            W = S * self.wq  # (*R, V, f)
            if self.w2 is not None:
                W = W * self.w2
            if self._plan is None:
                self._plan = kernels.PowerPlan(self.Y, w, x, v, input_groups=groups,
                                               output_weights=self.w2_out)
            ms = self._plan(W)  # type: ignore[operator]
        else:
            CW = C * self.wq  # (*R, g, g, V, f)
            if self.w2 is not None:
                CW = CW * self.w2
            ms = kernels.weighted_power(self.Y, w, x, v, None, input_groups=groups, cross_weights=CW,
                                        output_weights=self.w2_out)
        return np.sqrt(np.maximum(ms, 0.0))
