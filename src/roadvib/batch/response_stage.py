"""The response and comfort stage of a batch, and what each worker prepares for it once.

:func:`response_rows` adds, for every segment, track, vehicle and speed of a chunk, the
spectral response RMS and the ISO 2631-1 comfort (a_v and its class) computed on the
segment track's own PSD. What depends only on the configuration and a frequency grid
is prepared once per worker process (:func:`prepared`): the vehicles with their
receptances memoised per grid, the response grid with its power-kernel plan
(:class:`_Grid`, :class:`~roadvib.response.power.BandRms`), the seat-comfort FRFs and
weightings (:class:`~roadvib.response.comfort.SeatComfortRows`) and the query plans of the
PSD tables (:class:`_Tables`). The values are those of
:func:`roadvib.response.spectral.response` and
:func:`roadvib.response.comfort.spectral_comfort` per segment, to round-off (the power
kernel evaluates all segment tracks of a grid in one call, ``road_axes=1``).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from roadvib.batch.config import BatchConfig
from roadvib.errors import AnalysisError, ParameterError
from roadvib.profile import Profile
from roadvib.response import comfort as comfort_mod
from roadvib.response import spectral as resp_mod
from roadvib.response.power import BandRms
from roadvib.road import spectrum as spec
from roadvib.road.input_spectrum import RoadSpectrum, check_band
from roadvib.vehicle.base import VehicleModel
from roadvib.vehicle.frf import FRF

__all__ = ["COMFORT_POINTS", "RESPONSE_COLUMNS", "RESPONSE_OUTPUTS", "long_enough", "prepared",
           "response_rows"]


def _cache_receptance(model: Any) -> Any:
    """``model`` with its :meth:`~roadvib.vehicle.base.VehicleModel.output_receptance`
    memoised on this instance, keyed on the frequency grid (Hz, exact bytes) and the
    outputs.

    The receptance depends only on the vehicle and the frequencies (the speed enters
    through the grid), and every full segment of the files of a survey has the same grid, so
    the response, comfort and locate stages solve it once per worker, vehicle, speed and
    grid instead of once per segment and track. A copy is returned each time, so callers see exactly
    what an uncached call gives.
    """
    solve = model.output_receptance
    memo: dict[tuple[Any, ...], np.ndarray] = {}

    def output_receptance(frequency_hz: np.ndarray, outputs: Any) -> np.ndarray:
        f = np.ascontiguousarray(frequency_hz, dtype=float)
        key = (f.shape, f.tobytes(), tuple(outputs))
        if key not in memo:
            memo[key] = solve(f, outputs)
        return memo[key].copy()

    output_receptance.memo = memo  # type: ignore[attr-defined]
    model.output_receptance = output_receptance  # this instance's own
    return model


class _Prepared:
    """What a batch computes from its configuration alone, kept by each worker process for
    all the files it analyses: the vehicles (receptance memoised per frequency grid) and the
    per-grid precomputations of the response and comfort stages (:class:`_Grid`,
    :class:`~roadvib.response.comfort.SeatComfortRows`), keyed on the vehicle label and the
    exact bytes of the grid. Files of one survey share a sample interval and segment length,
    so their full segments share these grids; a file of another length adds its last
    segment's grid. Bounded: cleared when it holds more than :attr:`max_grids` grids."""

    max_grids = 64

    def __init__(self, config: BatchConfig) -> None:
        from roadvib.vehicle.library import vehicle_from_dict

        self.models = {k: _cache_receptance(vehicle_from_dict(v)) for k, v in config.vehicle_specs.items()}
        self.grids: dict[tuple[Any, ...], Any] = {}

    def trim(self) -> None:
        """Drop the grids (and the memoised receptances) when there are too many."""
        memos = [getattr(model.output_receptance, "memo", {}) for model in self.models.values()]
        if len(self.grids) > self.max_grids or any(len(m) > self.max_grids for m in memos):
            self.grids.clear()
            for memo in memos:
                memo.clear()


_PREPARED: dict[str, _Prepared] = {}


def prepared(config: BatchConfig) -> _Prepared:
    """This process's :class:`_Prepared` of ``config`` (by its configuration hash; the last
    few configurations are kept)."""
    key = config.config_hash
    prep = _PREPARED.get(key)
    if prep is None:
        if len(_PREPARED) >= 4:
            _PREPARED.clear()
        prep = _PREPARED[key] = _Prepared(config)
    prep.trim()
    return prep


def long_enough(a: float, b: float, config: BatchConfig) -> bool:
    """Spectral analyses need at least half a segment (a shorter last piece gets nulls)."""
    return bool(b - a >= 0.5 * config.segment_length_m * (1 - 1e-9))


#: Response outputs reported (when the vehicle has them) and their column names.
RESPONSE_OUTPUTS = {
    "heave_acceleration": "heave_acc_rms_m_per_s2",
    "pitch_acceleration": "pitch_acc_rms_rad_per_s2",
}
RESPONSE_COLUMNS = ("segment", "track", "start_m", "end_m", "vehicle", "speed_km_per_h",
                    *RESPONSE_OUTPUTS.values(), "aw_m_per_s2", "comfort_class")
_TRACKS = ("left", "right")
#: Points of the comfort frequency grid (log-spaced over each speed's band).
COMFORT_POINTS = 1200


class _Grid:
    """What :func:`roadvib.response.spectral.response` computes from the vehicle, the speeds
    and a spectrum's frequency grid alone, once per file, vehicle and grid: the band clipped
    to the road PSD's support, the frequency grid and the vehicle's FRF on it; :meth:`rms`
    evaluates the road PSDs of many segment tracks in one call of the power kernel
    (:func:`roadvib.response.power.band_rms` with ``road_axes=1``)."""

    def __init__(self, model: VehicleModel, outs: list[str], v: np.ndarray,
                 band: tuple[float, float], support: tuple[float, float]) -> None:
        n1, n2 = check_band(band)
        lo_s, hi_s = support
        self.n1e, self.n2e = max(n1, lo_s), min(n2, hi_s)
        if not self.n1e < self.n2e:
            raise AnalysisError(
                f"band {n1:g}-{n2:g} cycles/m lies outside the road PSD's range {lo_s:g}-{hi_s:g} cycles/m"
            )
        ppd = resp_mod.DEFAULT_POINTS_PER_DECADE
        f_lo, f_hi = float(v.min()) * self.n1e, float(v.max()) * self.n2e
        npts = int(np.ceil(np.log10(f_hi / f_lo) * ppd)) + 1
        f = np.geomspace(f_lo, f_hi, max(npts, 3))
        self.f, self.v = f, v
        self.band_hz = (v * self.n1e, v * self.n2e)
        self.frf = FRF.from_model(model, f, v, outs)
        self._rms = BandRms(self.frf, self.band_hz)

    def rms(self, S: np.ndarray) -> np.ndarray:
        """RMS ``(o, V)`` for the temporal road PSD ``S`` ``(V, f)`` on :attr:`f` (m²/Hz), as
        ``response(...).rms``; ``(R, o, V)`` for the PSDs of ``R`` roads ``(R, V, f)``."""
        return self._rms(S, road_axes=np.ndim(S) - 2)


class _Tables:
    """The PSD tables (``n > 0``) of many segment tracks on one spatial-frequency grid, as
    :meth:`RoadSpectrum.from_spectrum` tabulates them (log-log interpolation), with
    :meth:`RoadSpectrum.temporal_psd` of all of them at once: the log of the tables, the
    query points, their interval on the grid and the masks once for all tables (the
    arithmetic of :func:`numpy.interp`, so the same values)."""

    tiny = 1e-300

    def __init__(self, n: np.ndarray, rows: list[np.ndarray]) -> None:
        keep = n > 0
        self.n = n[keep]
        g = np.stack([r[keep] for r in rows])
        if self.n.size < 2 or np.any(np.diff(self.n) <= 0):
            raise ParameterError("n", "need at least 2 increasing positive spatial frequencies")
        if np.any(~np.isfinite(g)) or np.any(g < 0):
            raise ParameterError("gd", "PSD values must be finite and >= 0")
        self.g = g
        self.support = (float(self.n[0]), float(self.n[-1]))
        with np.errstate(divide="ignore"):
            self.logg = np.log(np.maximum(g, self.tiny))
            self.logn = np.log(self.n)

    def plan(self, frequency_hz: np.ndarray, speed_m_s: float | np.ndarray) -> tuple[Any, ...]:
        """What :meth:`temporal_psd` needs of the query alone (the spatial frequencies
        ``f/V``, their interval on the grid, the masks): it depends on the grid and the
        query, not on the tables, so a batch keeps it for every file on that grid."""
        v = np.asarray(speed_m_s, dtype=float)
        n_arr = np.asarray(frequency_hz, dtype=float) / v
        lo, hi = self.support
        xp = self.logn
        with np.errstate(divide="ignore"):
            xq = np.log(np.clip(n_arr, lo, hi))
        x = xq.ravel()
        j = np.clip(np.searchsorted(xp, x, side="right") - 1, 0, xp.size - 2)
        on_node = x == xp[j]
        return (v, xq.shape, j, x - xp[j], on_node, j[on_node], x == xp[-1], (n_arr < lo) | (n_arr > hi))

    def temporal_psd(self, frequency_hz: np.ndarray, speed_m_s: float | np.ndarray, *,
                     plan: tuple[Any, ...] | None = None) -> np.ndarray:
        """``S(f; V) = Gd(f/V)/V`` of every table, m²/Hz, shape ``(tables, *broadcast(f, V))``
        (``plan``: :meth:`plan` of the same query, or computed here).

        The log-log interpolation is :func:`numpy.interp`'s arithmetic on ``log Gd`` over
        ``log n`` (its slopes, the exact node and end values), for all tables at once."""
        v, shape, j, dxq, on_node, j_node, last, outside = (
            self.plan(frequency_hz, speed_m_s) if plan is None else plan)
        fp = self.logg
        slope = (fp[:, 1:] - fp[:, :-1]) / (self.logn[1:] - self.logn[:-1])  # numpy.interp's slopes
        out = slope[:, j] * dxq + fp[:, j]
        out[:, on_node] = fp[:, j_node]
        out[:, last] = fp[:, -1:]
        out = np.exp(out.reshape(fp.shape[0], *shape))
        out = np.where(outside, 0.0, out)
        return np.where(out <= self.tiny * 10, 0.0, out) / v


def response_rows(chunk: Profile, config: BatchConfig, models: dict[str, VehicleModel], seg0: int,
              start: np.ndarray, end: np.ndarray, spectra: list[spec.SpatialSpectrum | None],
              rows: dict[str, list[Any]], timings: dict[str, float],
              grids: dict[tuple[Any, ...], Any]) -> np.ndarray:
    """Append to ``rows`` (segment x track x vehicle x speed) the response RMS and ISO 2631-1
    comfort by the spectral method on each segment's own PSD; return the worst a_v
    (m/s²) per segment. The seconds spent in the comfort evaluation are added to
    ``timings["comfort"]``. ``grids`` holds this file's per-grid precomputations."""
    speeds = np.asarray(config.speeds_m_s)
    v = np.atleast_1d(np.asarray(speeds, dtype=float))
    band = config.bands.response_cycles_per_m
    aw_max = np.full(start.size, np.nan)
    outputs = {label: [o for o in RESPONSE_OUTPUTS if o in model.output_names()]
               for label, model in models.items()}
    segs = [j for j, (a, b) in enumerate(zip(start, end, strict=True)) if long_enough(a, b, config)]
    n_tracks = min(2, chunk.n_tracks)
    # the segment tracks on each spatial-frequency grid, and their tables
    members: dict[bytes, list[tuple[int, int]]] = {}
    for j in segs:
        sp = spectra[j]
        assert sp is not None
        for k in range(n_tracks):
            members.setdefault(sp.n.tobytes(), []).append((j, k))
    tables = {key: _Tables(spectra[mem[0][0]].n, [spectra[j].gd[k] for j, k in mem])  # type: ignore[union-attr]
              for key, mem in members.items()}
    # (segment, track, vehicle) -> (rms (o, V), band (n1, n2)); the comfort's road PSD is
    # the table's (one-track-group vehicles) or the response's own (two-track vehicles)
    res: dict[tuple[int, int, str], tuple[np.ndarray, tuple[float, float]]] = {}
    roads: dict[tuple[int, int, str], RoadSpectrum] = {}
    for label, model in models.items():
        outs = outputs[label]
        groups = np.asarray(model.input_tracks(), dtype=int)
        if np.any(groups != groups[0]):  # two tracks: the library's own path
            for mem in members.values():
                for j, k in mem:
                    r = resp_mod.response(model, RoadSpectrum.from_psd(spectra[j], track=k), speeds,  # type: ignore[arg-type]
                                          outputs=outs, band=band, keep_psd=False, track=k)
                    res[j, k, label] = (r.rms, r.band_cycles_per_m)
                    roads[j, k, label] = r.road
            continue
        for key, mem in members.items():
            tab = tables[key]
            gkey = ("response", label, key)
            if gkey not in grids:
                grids[gkey] = _Grid(model, outs, v, band, tab.support)
            g = grids[gkey]
            pkey: tuple[Any, ...] = ("psd plan", key, "response", label)
            if pkey not in grids:
                grids[pkey] = tab.plan(g.f[None, :], v[:, None])
            rms_all = g.rms(tab.temporal_psd(g.f[None, :], v[:, None], plan=grids[pkey]))  # (rows, o, V)
            for i, (j, k) in enumerate(mem):
                resp_mod.warn_if_wheel_lifts_off(outs, rms_all[i], speeds_m_s=v)
                res[j, k, label] = (rms_all[i], (g.n1e, g.n2e))
    tc = time.perf_counter()
    comfort: dict[tuple[int, int, str, int], tuple[float, str]] = {}
    for label, model in models.items():
        for iv, vv in enumerate(speeds):
            for key, mem in members.items():
                by_band: dict[tuple[float, float], list[int]] = {}
                for i, (j, k) in enumerate(mem):
                    by_band.setdefault(res[j, k, label][1], []).append(i)
                for (n1, n2), idx in by_band.items():
                    f = np.geomspace(vv * n1, vv * n2, COMFORT_POINTS)
                    if (mem[idx[0]][0], mem[idx[0]][1], label) in roads:
                        psds = np.stack([roads[mem[i][0], mem[i][1], label].temporal_psd(f, vv) for i in idx])
                    else:
                        pkey = ("psd plan", key, f.tobytes(), float(vv))
                        if pkey not in grids:
                            grids[pkey] = tables[key].plan(f, vv)
                        psds = tables[key].temporal_psd(f, vv, plan=grids[pkey])[idx]
                    ckey = ("comfort", label, f.tobytes(), float(vv))
                    if ckey not in grids:
                        grids[ckey] = comfort_mod.SeatComfortRows(model, f, vv)
                    a_v, classes = grids[ckey](psds)
                    for i, a, c in zip(idx, a_v, classes, strict=True):
                        comfort[mem[i][0], mem[i][1], label, iv] = (float(a), c)
    timings["comfort"] = timings.get("comfort", 0.0) + time.perf_counter() - tc
    for j in segs:
        a, b = start[j], end[j]
        for k in range(n_tracks):
            for label in models:
                outs = outputs[label]
                rms = res[j, k, label][0]
                for iv, vv in enumerate(speeds):
                    aw, cls = comfort[j, k, label, iv]
                    if not (math.isnan(aw) or aw <= aw_max[j]):  # nanmax of the speeds' a_v
                        aw_max[j] = aw
                    values = [seg0 + j, _TRACKS[k], float(a), float(b), label, float(vv * 3.6),
                              *(float(rms[outs.index(o), iv]) if o in outs else None
                                for o in RESPONSE_OUTPUTS), aw, cls]
                    for col, val in zip(RESPONSE_COLUMNS, values, strict=True):
                        rows[col].append(val)
    return aw_max
