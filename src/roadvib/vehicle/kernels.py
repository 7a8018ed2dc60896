"""Array kernels of the linear vehicle core: batched receptances, delays, weighted power.

All functions work on bare arrays with optional leading batch axes (parameter sets),
frequency on the last "sample" axis. Angular frequency ω in rad/s, positions in m,
speeds in m/s. See :class:`roadvib.vehicle.base.VehicleModel` for the model they serve.

The model is ``M q̈ + C q̇ + K q = Ku u + Cu u̇`` with ``m`` road inputs ``u_j(t) =
u(t − x_j/V)`` (input ``j`` a distance ``x_j`` behind the first axle). The receptance
of the generalised coordinates to each input (no delay) is

    G(ω) = (K − ω² M + iω C)⁻¹ (Ku + iω Cu)         [n × m],

an output ``y = (Dq + iω Dv) q + (Du + iω Dw) u`` has ``Y(ω) = (Dq + iωDv) G + (Du + iωDw)``,
and with the delays ``H(ω, V) = Σ_j Y_j(ω) e^{−iω x_j / V}``. A speed sweep only rotates
the input columns, so it needs no new solve.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np

__all__ = ["PowerPlan", "delay_phases", "input_receptance", "output_receptance", "weighted_power"]


def _broadcast_batch(*arrays: np.ndarray) -> tuple[tuple[int, ...], list[np.ndarray]]:
    """Common leading (batch) shape of matrices ``(..., r, c)`` and each broadcast to it,
    flattened to ``(B, r, c)`` contiguous float64."""
    arrs = [np.asarray(a, dtype=float) for a in arrays]
    shape = np.broadcast_shapes(*(a.shape[:-2] for a in arrs))
    flat = [np.ascontiguousarray(np.broadcast_to(a, (*shape, *a.shape[-2:]))).reshape(-1, *a.shape[-2:])
            for a in arrs]
    return shape, flat


def input_receptance(
    M: np.ndarray, C: np.ndarray, K: np.ndarray, Ku: np.ndarray, Cu: np.ndarray, omega: np.ndarray
) -> np.ndarray:
    """Receptance of the coordinates to each road input, without delay.

    Parameters
    ----------
    M, C, K
        Mass (kg, kg·m²), damping (N·s/m …) and stiffness (N/m …) matrices, shape
        ``(..., n, n)``; leading axes are parameter sets.
    Ku, Cu
        Road-input stiffness and damping matrices, shape ``(..., n, m)``.
    omega
        Angular frequencies, rad/s, shape ``(f,)``.

    Returns
    -------
    numpy.ndarray
        Complex ``G``, shape ``(..., f, n, m)``: coordinate amplitude per unit input amplitude.
    """
    w = np.ascontiguousarray(omega, dtype=float)
    shape, (Mb, Cb, Kb, Kub, Cub) = _broadcast_batch(M, C, K, Ku, Cu)
    n, m = Kub.shape[-2:]
    G = np.empty((Mb.shape[0], w.size, n, m), dtype=complex)
    _receptance(Mb, Cb, Kb, Kub, Cub, w, G)
    return G.reshape(*shape, w.size, n, m)


def output_receptance(
    M: np.ndarray,
    C: np.ndarray,
    K: np.ndarray,
    Ku: np.ndarray,
    Cu: np.ndarray,
    omega: np.ndarray,
    Dq: np.ndarray,
    Dv: np.ndarray,
    Du: np.ndarray,
    Dw: np.ndarray,
    orders: np.ndarray,
) -> np.ndarray:
    """Receptance of outputs to each road input from the model matrices, in one pass.

    ``Y = ((Dq + iωDv) G + Du + iωDw) · (iω)^order`` with ``G`` of :func:`input_receptance`,
    without the intermediate arrays: per parameter set and frequency one small solve and
    one small product.

    Parameters
    ----------
    M, C, K, Ku, Cu
        Model matrices as in :func:`input_receptance`, ``(..., n, n)`` and ``(..., n, m)``.
    omega
        Angular frequencies, rad/s, ``(f,)``.
    Dq, Dv
        Output weights on coordinates and their velocities, ``(..., o, n)``.
    Du, Dw
        Output weights on road inputs and their rates, ``(..., o, m)``.
    orders
        Time-derivative order of each output (0, 1, 2), ``(o,)``.

    Returns
    -------
    numpy.ndarray
        Complex ``Y``, shape ``(..., f, o, m)``.
    """
    w = np.ascontiguousarray(omega, dtype=float)
    shape, (Mb, Cb, Kb, Kub, Cub, Dqb, Dvb, Dub, Dwb) = _broadcast_batch(M, C, K, Ku, Cu, Dq, Dv, Du, Dw)
    o, m = Dub.shape[-2:]
    Y = np.empty((Mb.shape[0], w.size, o, m), dtype=complex)
    _output_receptance(Mb, Cb, Kb, Kub, Cub, Dqb, Dvb, Dub, Dwb,
                       np.ascontiguousarray(orders, dtype=np.int64), w, Y)
    return Y.reshape(*shape, w.size, o, m)


@numba.njit(cache=True, inline="always")
def _workspace(n, m):  # pragma: no cover - compiled
    """Real and imaginary parts of the ``n × n`` system and of the ``n × m`` right-hand side
    that :func:`_load_system` fills and :func:`_solve_in_place` solves."""
    return np.empty((n, n)), np.empty((n, n)), np.empty((n, m)), np.empty((n, m))


@numba.njit(cache=True, inline="always")
def _load_system(M, C, K, Ku, Cu, b, wf, ar, ai, xr, xi):  # pragma: no cover - compiled
    """``a = K − ω²M + iωC`` and ``x = Ku + iωCu`` of batch ``b`` at ``ω = wf``, as real and
    imaginary parts."""
    n, m = xr.shape
    w2 = wf * wf
    for i in range(n):
        for j in range(n):
            ar[i, j] = K[b, i, j] - w2 * M[b, i, j]
            ai[i, j] = wf * C[b, i, j]
        for j in range(m):
            xr[i, j] = Ku[b, i, j]
            xi[i, j] = wf * Cu[b, i, j]


@numba.njit(cache=True, inline="always")
def _swap_rows(re, im, k, piv):  # pragma: no cover - compiled
    """Swap rows ``k`` and ``piv`` of the split complex matrix ``re + i·im``."""
    for j in range(re.shape[1]):
        t = re[k, j]
        re[k, j] = re[piv, j]
        re[piv, j] = t
        t = im[k, j]
        im[k, j] = im[piv, j]
        im[piv, j] = t


@numba.njit(cache=True, inline="always")
def _solve_in_place(ar, ai, xr, xi):  # pragma: no cover - compiled
    """Solve ``a X = x`` for a small complex ``a = ar + i·ai`` (n × n) by Gaussian
    elimination with partial pivoting (largest ``|a_ik|``); ``x = xr + i·xi`` (n × m) is
    overwritten by ``X``. Complex arithmetic on split real and imaginary parts (faster
    than LAPACK's per-call overhead for n ≲ 20, and than complex numbers here)."""
    n, m = xr.shape
    for k in range(n):
        piv = k
        best = ar[k, k] ** 2 + ai[k, k] ** 2
        for i in range(k + 1, n):
            mag = ar[i, k] ** 2 + ai[i, k] ** 2
            if mag > best:
                best = mag
                piv = i
        if piv != k:
            _swap_rows(ar, ai, k, piv)
            _swap_rows(xr, xi, k, piv)
        ir = ar[k, k] / best  # 1 / a_kk, kept on the diagonal
        ii = -ai[k, k] / best
        ar[k, k] = ir
        ai[k, k] = ii
        for i in range(k + 1, n):
            fr = ar[i, k] * ir - ai[i, k] * ii
            fi = ar[i, k] * ii + ai[i, k] * ir
            if fr != 0 or fi != 0:
                for j in range(k + 1, n):
                    ar[i, j] -= fr * ar[k, j] - fi * ai[k, j]
                    ai[i, j] -= fr * ai[k, j] + fi * ar[k, j]
                for j in range(m):
                    xr[i, j] -= fr * xr[k, j] - fi * xi[k, j]
                    xi[i, j] -= fr * xi[k, j] + fi * xr[k, j]
    for k in range(n - 1, -1, -1):
        ir = ar[k, k]
        ii = ai[k, k]
        for j in range(m):
            sr = xr[k, j]
            si = xi[k, j]
            for i in range(k + 1, n):
                sr -= ar[k, i] * xr[i, j] - ai[k, i] * xi[i, j]
                si -= ar[k, i] * xi[i, j] + ai[k, i] * xr[i, j]
            xr[k, j] = sr * ir - si * ii
            xi[k, j] = sr * ii + si * ir


@numba.njit(cache=True)
def _receptance(M, C, K, Ku, Cu, w, G):  # pragma: no cover - compiled
    """``G[b, f] = (K − ω²M + iωC)⁻¹ (Ku + iωCu)`` for every batch ``b`` and frequency."""
    nb, nf, n, m = G.shape
    ar, ai, xr, xi = _workspace(n, m)
    for b in range(nb):
        for f in range(nf):
            _load_system(M, C, K, Ku, Cu, b, w[f], ar, ai, xr, xi)
            _solve_in_place(ar, ai, xr, xi)
            for i in range(n):
                for j in range(m):
                    G[b, f, i, j] = complex(xr[i, j], xi[i, j])


@numba.njit(cache=True)
def _output_receptance(M, C, K, Ku, Cu, Dq, Dv, Du, Dw, orders, w, Y):  # pragma: no cover - compiled
    """``Y[b, f] = ((Dq + iωDv) G + Du + iωDw) · (iω)^order`` with ``G`` solved in place."""
    nb, nf, no, m = Y.shape
    n = M.shape[1]
    ar, ai, xr, xi = _workspace(n, m)
    for b in range(nb):
        for f in range(nf):
            wf = w[f]
            _load_system(M, C, K, Ku, Cu, b, wf, ar, ai, xr, xi)
            _solve_in_place(ar, ai, xr, xi)
            for o in range(no):
                dr, di = 1.0, 0.0  # (iω)^order
                for _ in range(orders[o]):
                    dr, di = -di * wf, dr * wf
                for j in range(m):
                    sr = Du[b, o, j]
                    si = wf * Dw[b, o, j]
                    for i in range(n):
                        cr = Dq[b, o, i]
                        ci = wf * Dv[b, o, i]
                        sr += cr * xr[i, j] - ci * xi[i, j]
                        si += cr * xi[i, j] + ci * xr[i, j]
                    Y[b, f, o, j] = complex(sr * dr - si * di, sr * di + si * dr)


def delay_phases(omega: np.ndarray, offsets_m: np.ndarray, speeds_m_s: np.ndarray) -> np.ndarray:
    """Delay factors ``exp(−iω x_j / V)``, shape ``(V, f, m)``.

    Parameters
    ----------
    omega
        Angular frequencies, rad/s, ``(f,)``.
    offsets_m
        Distance of each road input behind the first axle, m, ``(m,)``.
    speeds_m_s
        Speeds, m/s, ``(V,)``.
    """
    w = np.asarray(omega, dtype=float)
    x = np.asarray(offsets_m, dtype=float)
    v = np.atleast_1d(np.asarray(speeds_m_s, dtype=float))
    return np.exp(-1j * w[None, :, None] * x[None, None, :] / v[:, None, None])


def weighted_power(
    Y: np.ndarray,
    omega: np.ndarray,
    offsets_m: np.ndarray,
    speeds_m_s: np.ndarray,
    weights: np.ndarray | None,
    *,
    input_groups: np.ndarray | None = None,
    cross_weights: np.ndarray | None = None,
    output_weights: np.ndarray | None = None,
) -> np.ndarray:
    """``Σ_f W(V, f) |Σ_j Y_j(f) e^{−iω_f x_j/V}|²`` for every parameter set, output and speed,
    and for many weightings (roads) at once.

    This is the mean square of a response when ``W(V, f) = S(f; V) Δf`` is the one-sided
    road PSD at speed ``V`` times the frequency step. It expands the squared sum into
    cross terms ``Re(Y_j Y_k* e^{−iω(x_j−x_k)/V})``; the products ``Y_j Y_k*`` of all pairs
    are laid side by side (one block of frequencies per distinct offset difference, real
    and imaginary parts) so that the whole speed sweep, for every road, is one matrix
    product ``(…·o, blocks·f) @ (blocks·f, R·V)`` (one BLAS call: the pair products are
    computed once per call and shared by the ``R·V`` weight columns) and never forms the
    ``(…, V, f)`` grid.

    Parameters
    ----------
    Y
        Output receptances to each input, ``(..., f, o, m)`` (from :func:`output_receptance`).
    omega
        Angular frequencies, rad/s, ``(f,)``.
    offsets_m
        Input offsets behind the first axle, m, ``(m,)``.
    speeds_m_s
        Speeds, m/s, ``(V,)``.
    weights
        ``W``, shape ``(V, f)`` (or ``(f,)`` for the same weight at every speed), or
        ``(*R, V, f)`` (``V`` may be 1) with leading road axes ``R``: independent
        weightings (e.g. the PSDs of many road segments) evaluated together.
    input_groups
        Track index of each input; with ``weights``, inputs on different tracks are
        uncorrelated (their pairs add nothing); default: every input on track 0 (fully
        coherent, delayed copies).
    cross_weights
        General form replacing ``weights``: complex ``W_ab(V, f)`` for
        every pair of tracks, shape ``(*R, g, g, V, f)`` (``V`` may be 1; Hermitian in
        ``a, b``; ``g`` tracks numbered by ``input_groups``; optional leading road axes
        ``R``), e.g. the track cross-spectral matrix ``S_ab(f; V) = E[Z_a Z_b*]`` times
        ``Δf``. The pair ``j, k`` then adds ``Re(Y_j Y_k* W_{t_j t_k} e^{−iω(x_j−x_k)/V})``
        (measured roads: unequal auto-spectra, complex cross-spectra).
    output_weights
        Optional real factor ``U_o(f)`` per output and frequency, ``(o, f)``, multiplying
        output ``o``'s terms (e.g. a squared frequency weighting ``|W_o(f)|²`` of its own
        per output: ``Σ_f U_o W |…|²``); applied to the pair products, so every road and
        speed column still shares one matrix product.

    Returns
    -------
    numpy.ndarray
        Real array ``(*R, ..., o, V)`` (``R`` the road axes of the weights, none for
        ``(V, f)``).
    """
    if cross_weights is None:  # uncorrelated tracks: the prepared form, used once
        if weights is None:
            raise ValueError("weights are needed unless cross_weights is given")
        return PowerPlan(Y, omega, offsets_m, speeds_m_s, input_groups=input_groups,
                         output_weights=output_weights)(weights)
    w = np.asarray(omega, dtype=float)
    x = np.asarray(offsets_m, dtype=float)
    v = np.atleast_1d(np.asarray(speeds_m_s, dtype=float))
    m = x.size
    nf, nv = w.size, v.size
    groups = np.zeros(m, dtype=int) if input_groups is None else np.asarray(input_groups)
    lead, no = Y.shape[:-3], Y.shape[-2]
    # the general form: complex weights per pair of tracks
    CW = np.asarray(cross_weights)
    ng = int(groups.max()) + 1
    if CW.ndim < 4 or CW.shape[-4:-2] != (ng, ng):
        raise ValueError(f"cross_weights must have shape (..., {ng}, {ng}, V, f), got {CW.shape}")
    roads = CW.shape[:-4]
    CW = np.broadcast_to(CW, (*roads, ng, ng, nv, nf))
    CW = CW.reshape(-1, ng, ng, nv, nf) if roads else CW[None]
    nr = CW.shape[0]
    # move frequency last for matmul: (..., o, m, f)
    Yt = np.moveaxis(Y, -3, -1)
    acc = np.zeros((*lead, no, nr * nv))
    for j in range(m):
        for k in range(j, m):
            P = Yt[..., j, :] * np.conj(Yt[..., k, :])  # (..., o, f)
            if output_weights is not None:
                P = P * output_weights
            E = np.exp(-1j * w[:, None] * (x[j] - x[k]) / v[None, :])  # (f, V)
            if nr == 1:
                Q = CW[0, groups[j], groups[k]].T * E  # (f, V)
            else:
                Q = (np.moveaxis(CW[:, groups[j], groups[k]], -1, 0) * E[:, None, :]).reshape(nf, nr * nv)
            acc += (1.0 if j == k else 2.0) * (P.real @ Q.real - P.imag @ Q.imag)
    out = acc.reshape(*lead, no, -1, nv)  # (*lead, o, R·V) → (*R, *lead, o, V)
    return np.moveaxis(out, -2, 0).reshape(*roads, *lead, no, nv)


class PowerPlan:
    """:func:`weighted_power` with uncorrelated tracks, prepared for one set of receptances,
    speeds and output weights: the pair products ``Y_j Y_k*`` of all input pairs (the matrix
    ``P``, ``(…·o, blocks·f)``) and the delay phases ``cos, sin(ω Δx/V)`` of each distinct
    offset difference ``Δx`` are formed once. Each call then evaluates its roads in one of
    two ways, chosen by size alone (so a given plan always takes the same one):

    * a large sweep (many parameter sets x speeds x frequencies, e.g. ``benchmarks/frf.py``)
      builds the weight blocks of its roads and does the one matrix product
      ``(…·o, blocks·f) @ (blocks·f, R·V)`` (BLAS at DGEMM speed);
    * a small one (at most :attr:`folded_limit` values of ``(…·o) x V x f``, e.g. a batch:
      one vehicle, a few outputs and speeds, many segments) folds the phases into the pair
      products once, ``Q[(…, o), V, f] = Σ_blocks P · phase``, and each call is the
      contraction ``Σ_f Q W`` per speed (a batched matrix product): no weight blocks are
      written, and a call reads its weights once.

    Both are :func:`weighted_power`, equal to round-off (the sums associate differently).

    Parameters
    ----------
    Y, omega, offsets_m, speeds_m_s, input_groups, output_weights
        As :func:`weighted_power`.
    """

    def __init__(self, Y: np.ndarray, omega: np.ndarray, offsets_m: np.ndarray,
                 speeds_m_s: np.ndarray, *, input_groups: np.ndarray | None = None,
                 output_weights: np.ndarray | None = None) -> None:
        w = np.asarray(omega, dtype=float)
        x = np.asarray(offsets_m, dtype=float)
        v = np.atleast_1d(np.asarray(speeds_m_s, dtype=float))
        m = x.size
        nf, nv = w.size, v.size
        groups = np.zeros(m, dtype=int) if input_groups is None else np.asarray(input_groups)
        self.lead, self.no, self.nf, self.nv = Y.shape[:-3], Y.shape[-2], nf, nv
        # every distinct offset difference between inputs on one track is one block of weights
        # over frequency; the pair products of all input pairs are written next to each other
        # so that the sum over pairs, frequencies, roads and the speed sweep is ONE matrix
        # product (B·o, blocks·f) @ (blocks·f, R·V)
        slots: dict[float, tuple[int, int]] = {}
        pairs = []
        for j in range(m):
            for k in range(j, m):
                if groups[j] != groups[k]:
                    continue
                dx = float(x[j] - x[k])
                if dx not in slots:
                    n_used = 2 * len(slots) - sum(1 for d in slots if d == 0.0)
                    slots[dx] = (n_used, -1 if dx == 0.0 else n_used + 1)
                pairs.append((j, k, *slots[dx], 1.0 if j == k else 2.0))
        self.empty = not pairs
        if self.empty:
            return
        self.n_blocks = max(max(r, i) for _, _, r, i, _ in pairs) + 1
        self.phases: list[tuple[int, int, Any, Any]] = []  # (r, i, cos, sin) per slot; None for Δx = 0
        for dx, (r, i) in slots.items():
            if i < 0:
                self.phases.append((r, i, None, None))
            else:
                theta = w[None, :] * dx / v[:, None]  # (V, f)
                self.phases.append((r, i, np.cos(theta), np.sin(theta)))
        Yb = np.ascontiguousarray(Y, dtype=complex).reshape(-1, nf, self.no, m)
        P = np.zeros((Yb.shape[0] * self.no, self.n_blocks * nf))
        pj, pk, pr, pi_, pf = (np.array(c) for c in zip(*pairs, strict=True))
        _pair_products(Yb, pj.astype(np.int64), pk.astype(np.int64), pr.astype(np.int64),
                       pi_.astype(np.int64), pf.astype(float), P)
        if output_weights is not None:
            P.reshape(-1, self.no, self.n_blocks, nf)[...] *= np.asarray(output_weights, dtype=float)[None, :, None, :]
        self.P = P
        self.folded: np.ndarray | None = None
        if P.shape[0] * nv * nf <= self.folded_limit:
            Pb = P.reshape(P.shape[0], self.n_blocks, nf)
            Q = np.zeros((nv, P.shape[0], nf))
            for r, i, cos, sin in self.phases:
                if i < 0:
                    Q += Pb[None, :, r, :]
                else:
                    Q += Pb[None, :, r, :] * cos[:, None, :] + Pb[None, :, i, :] * sin[:, None, :]
            self.folded = Q  # (V, rows, f)

    #: Largest ``rows x V x f`` evaluated by the folded contraction (else the one GEMM).
    folded_limit = 1 << 20

    def __call__(self, weights: np.ndarray) -> np.ndarray:
        """``Σ_f W |Σ_j Y_j e^{−iωx_j/V}|²`` for the weights ``W`` ``(V, f)``, ``(f,)`` or
        ``(*R, V, f)`` (as :func:`weighted_power`); ``(*R, ..., o, V)``."""
        W = np.asarray(weights, dtype=float)
        roads = W.shape[:-2]
        nv, nf, no, lead = self.nv, self.nf, self.no, self.lead
        if self.empty:
            return np.zeros((*roads, *lead, no, nv))
        Wr = np.broadcast_to(W, (*roads, nv, nf)).reshape(-1, nv, nf)  # (R, V, f)
        nr = Wr.shape[0]
        if self.folded is not None:  # Σ_f Q[v, q, f] W[r, v, f], a matrix product per speed
            prod = np.matmul(self.folded, np.moveaxis(Wr, 0, -1))  # (V, rows, R)
            out = np.moveaxis(prod, 0, -1).reshape(*lead, no, nr, nv)
            return np.moveaxis(out, -2, 0).reshape(*roads, *lead, no, nv)
        # the weights of each block, stored as (R, V, blocks, f): every road's and speed's
        # column of the product is a contiguous row here (the fills run along f)
        blocks = np.empty((nr, nv, self.n_blocks, nf))
        for r, i, cos, sin in self.phases:
            if i < 0:
                blocks[:, :, r] = Wr
            else:
                np.multiply(Wr, cos, out=blocks[:, :, r])
                np.multiply(Wr, sin, out=blocks[:, :, i])
        out = (self.P @ blocks.reshape(nr * nv, self.n_blocks * nf).T).reshape(*lead, no, -1, nv)
        return np.moveaxis(out, -2, 0).reshape(*roads, *lead, no, nv)


@numba.njit(cache=True)
def _pair_products(Y, pj, pk, pr, pi, pf, P):  # pragma: no cover - compiled
    """Accumulate ``pf · Y_j Y_k*`` of every pair into ``P[(b, o), (block, f)]``: the real
    part in block ``pr``, the imaginary part in block ``pi`` (none if ``pi < 0``)."""
    nb, nf, no, _ = Y.shape
    for b in range(nb):
        for f in range(nf):
            for o in range(no):
                row = b * no + o
                for q in range(pj.size):
                    c = Y[b, f, o, pj[q]] * np.conj(Y[b, f, o, pk[q]])
                    P[row, pr[q] * nf + f] += pf[q] * c.real
                    if pi[q] >= 0:
                        P[row, pi[q] * nf + f] += pf[q] * c.imag
