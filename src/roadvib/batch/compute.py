"""The per-file computation of a batch: one pure function, file in, tidy tables out.

:func:`compute_file` reads one profile, checks it and computes per segment

* IRI of the left and right tracks and their mean (MRI), m/km (:mod:`roadvib.road.roughness`);
* ISO 8608 class and fitted Gd(n0) per track (:mod:`roadvib.road.spectrum`);
* long-wave content: RMS elevation in the configured wavelength band (default 30–100 m),
  mm, per track;
* the spectral response RMS of each configured vehicle at each configured speed and its
  ISO 2631-1 comfort (:mod:`roadvib.response.spectral`, :mod:`roadvib.response.comfort`);
* repair flags from the configured thresholds.

The first two tracks are taken as left and right (a one-track profile has no right
columns' values: they are null, and the MRI is the left IRI). Spectral analyses (ISO 8608,
response, comfort) need at least half a segment: a shorter last piece gets nulls there.

Memory stays bounded on long files: IRI runs once over each track (a streaming kernel
whose state is carried across segments, as ASTM E1926 asks), and everything else runs
chunk by chunk (``chunk_length``, whole segments) on a window extended by an overlap of
three times the longest wavelength of the long-wave band on each side, so that filters
settle outside the segments they report on. Nothing but the small result tables leaves
the worker.

An analysis whose library module is not installed in this version is left out (its
columns are absent) and named in the result's ``skipped`` list.
"""

from __future__ import annotations

import importlib
import math
import time
import traceback
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np
import pyarrow as pa

from roadvib.batch.config import BatchConfig
from roadvib.batch.inputs import FileTask, input_identity
from roadvib.errors import AnalysisError, InputFileError, RoadvibError
from roadvib.profile import Profile
from roadvib.road.plausibility import check_iri_sampling

__all__ = ["FileResult", "compute_file", "segment_grid"]

_LABEL_COLUMNS = [("file", pa.string()), ("route", pa.string()), ("direction", pa.string()),
                  ("date", pa.string())]


@dataclass
class FileResult:
    """What :func:`compute_file` returns (small, picklable).

    Attributes
    ----------
    task
        The input.
    tables
        ``{"segments": Table, "response": Table}`` or ``None`` when the file failed.
    error
        ``{"file", "route", "stage", "message"}`` when the file failed.
    stats
        ``n_segments``, ``length_m``, ``seconds`` and summary figures.
    warnings
        Data warnings raised while reading or computing.
    skipped
        Analyses left out because their module is not available.
    identity
        Size, modification time and content hash of the input as read
        (:func:`~roadvib.batch.inputs.input_identity`), recorded for ``--resume``.
    timings
        Seconds spent in each stage of this file (``read``, ``check``, ``iri``, ``ride``,
        ``long_wave``, ``spectrum``, ``iso8608``, ``response``, ``comfort``, ``locate``,
        ``tables``), measured in the worker with :func:`time.perf_counter`; the driver adds
        ``write``. Not stored (``benchmarks/batch.py`` prints the breakdown).
    """

    task: FileTask
    tables: dict[str, pa.Table] | None = None
    error: dict[str, str] | None = None
    stats: dict[str, Any] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    identity: dict[str, Any] | None = None
    timings: dict[str, float] = field(default_factory=dict)


def _optional(module: str) -> Any:
    """The module, or ``None`` when this roadvib version does not have it."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name and (exc.name == module or module.startswith(exc.name + ".")):
            return None
        raise


def segment_grid(profile: Profile, segment_length: float) -> tuple[np.ndarray, np.ndarray]:
    """Segment bounds (m): ``[start + kL, min(start + (k+1)L, end)]`` covering the profile.

    A last piece shorter than one sample interval is dropped.
    """
    n = max(1, math.ceil((profile.length - profile.dx * 0.5) / segment_length))
    k = np.arange(n)
    start = profile.start + k * segment_length
    end = np.minimum(start + segment_length, profile.end)
    return start, end


def window(profile: Profile, a: float, b: float) -> Profile:
    """The samples of ``profile`` with chainage in ``[a, b]`` (m), by index arithmetic: no
    temporaries of the profile's length (unlike :meth:`Profile.crop`, which builds the
    distance axis); only the window is copied."""
    tol = 1e-9 * max(1.0, abs(profile.end))
    i0 = max(0, math.ceil((a - profile.start - tol) / profile.dx))
    i1 = min(profile.n_samples - 1, math.floor((b - profile.start + tol) / profile.dx))
    return Profile.from_arrays(profile.elevation[:, i0 : i1 + 1], profile.dx,
                               start=profile.start + i0 * profile.dx,
                               track_names=profile.track_names, name=profile.name)


def _cache_receptance(model: Any) -> Any:
    """``model`` with its :meth:`~roadvib.vehicle.base.VehicleModel.output_receptance`
    memoised on this instance, keyed on the frequency grid (Hz, exact bytes) and the
    outputs.

    The receptance depends only on the vehicle and the frequencies (the speed enters
    through the grid), and every full segment of a file has the same grid, so the response,
    comfort and locate stages of a file solve it once per vehicle, speed and grid instead
    of once per segment and track. A copy is returned each time, so callers see exactly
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

    model.output_receptance = output_receptance  # this file's own instance
    return model


# ---------------------------------------------------------------------- checks
def _check(profile: Profile, config: BatchConfig, task: FileTask) -> None:
    z = profile.elevation
    if not np.all(np.isfinite(z)):
        bad = np.flatnonzero(~np.isfinite(z).all(axis=0))
        raise InputFileError(
            task.path, f"{bad.size} samples missing (first at {profile.start + bad[0] * profile.dx:.2f} m); "
            "fill short gaps with [read] fill_gaps = \"1m\" in the batch configuration",
        )
    check_iri_sampling(profile.dx, profile.length, where=str(task.path))


# ---------------------------------------------------------------------- stages
def _iri(profile: Profile, config: BatchConfig, start: np.ndarray) -> dict[str, np.ndarray] | None:
    rough = _optional("roadvib.road.roughness")
    if rough is None:
        return None
    two = profile if profile.n_tracks <= 2 else profile.select(0, 1)  # no copy when <= 2
    res = rough.iri_segments(two, segment_length=config.segment_length_m)
    vals = np.full((2, start.size), np.nan)
    n = min(start.size, res.n_segments)
    if not np.allclose(res.start_m[:n], start[:n], rtol=0, atol=1e-6 * config.segment_length_m):
        raise AnalysisError("IRI segments do not line up with the batch segments")  # pragma: no cover
    vals[: res.iri_m_per_km.shape[0], :n] = res.iri_m_per_km[:, :n]
    mri = np.nanmean(vals[: res.iri_m_per_km.shape[0]], axis=0)
    return {"iri_left_m_per_km": vals[0], "iri_right_m_per_km": vals[1], "iri_mri_m_per_km": mri}


def _ride(chunk: Profile, start: np.ndarray, end: np.ndarray, cols: dict[str, Any],
          sl: slice) -> None:
    """Ride Number, profilograph PI0 (in/mi) and localized-roughness counts of the chunk's
    segments ``[start, end)`` into ``cols[...][sl]`` (the overlap feeds the filters)."""
    ride = _optional("roadvib.road.ride_quality")
    two = chunk if chunk.n_tracks <= 2 else chunk.select(0, 1)
    res = ride.ride_quality(two, bounds=(start, end))
    cols["rn"][sl] = res.rn
    cols["pi0_in_per_mi"][sl] = res.pi0_in_per_mi
    cols["localized_roughness_events"][sl] = res.localized_events


def _band_rms_mm(chunk: Profile, band_m: tuple[float, float], lo: np.ndarray, hi: np.ndarray
                 ) -> np.ndarray:
    """RMS (mm) per track of the elevation band-passed to wavelengths ``band_m`` (m), over
    each segment ``[lo, hi)`` of ``chunk`` (zero-phase 4th-order Butterworth in space)."""
    from scipy.signal import butter, sosfiltfilt

    nyq = 0.5 / chunk.dx
    sos = butter(4, [1.0 / band_m[1] / nyq, 1.0 / band_m[0] / nyq], btype="bandpass", output="sos")
    z = chunk.elevation - chunk.elevation.mean(axis=1, keepdims=True)
    zf = sosfiltfilt(sos, z, axis=1, padtype="odd", padlen=min(z.shape[1] - 1, 3 * round(band_m[1] / chunk.dx)))
    x = chunk.distance
    out = np.empty((chunk.n_tracks, lo.size))
    for j, (a, b) in enumerate(zip(lo, hi, strict=True)):
        m = (x >= a - 1e-9) & (x < b - 1e-9)
        out[:, j] = np.sqrt(np.mean(zf[:, m] ** 2, axis=1)) * 1e3
    return out


def _segment_spectra(chunk: Profile, config: BatchConfig, start: np.ndarray, end: np.ndarray
                     ) -> list[Any] | None:
    """Displacement PSD (:func:`roadvib.road.spectrum.psd`) of each segment ``[start, end]`` of
    ``chunk``, or ``None`` when the spectrum module is not available."""
    spec = _optional("roadvib.road.spectrum")
    if spec is None:
        return None
    longest = 1.0 / config.bands.response_cycles_per_m[0]
    shortest = max(1.0 / config.bands.response_cycles_per_m[1], 4 * chunk.dx)
    tracks = list(range(min(2, chunk.n_tracks)))
    return [spec.psd(window(chunk, a, b), longest_wavelength=longest, shortest_wavelength=shortest,
                     tracks=tracks) if _long_enough(a, b, config) else None
            for a, b in zip(start, end, strict=True)]


def _long_enough(a: float, b: float, config: BatchConfig) -> bool:
    """Spectral analyses need at least half a segment (a shorter last piece gets nulls)."""
    return bool(b - a >= 0.5 * config.segment_length_m * (1 - 1e-9))


def _iso8608(spectra: list[Any]) -> dict[str, Any]:
    """ISO 8608 class and Gd(n0) (w = 2, m³) of the left and right tracks of each spectrum."""
    spec = importlib.import_module("roadvib.road.spectrum")
    cls: list[list[str | None]] = [[None] * len(spectra) for _ in range(2)]
    g0 = np.full((2, len(spectra)), np.nan)
    for j, sp in enumerate(spectra):
        if sp is None:
            continue
        for k, fit in enumerate(spec.classify(sp).values()):
            cls[k][j] = fit.iso_class
            g0[k, j] = fit.gd_n0_m3
    return {"iso8608_class_left": cls[0], "iso8608_class_right": cls[1],
            "iso8608_gd_n0_left_m3": g0[0], "iso8608_gd_n0_right_m3": g0[1]}


#: Response outputs reported (when the vehicle has them) and their column names.
RESPONSE_OUTPUTS = {
    "heave_acceleration": "heave_acc_rms_m_per_s2",
    "pitch_acceleration": "pitch_acc_rms_rad_per_s2",
}
RESPONSE_COLUMNS = ("segment", "track", "start_m", "end_m", "vehicle", "speed_km_per_h",
                    *RESPONSE_OUTPUTS.values(), "aw_m_per_s2", "comfort_class")
_TRACKS = ("left", "right")


def _response(chunk: Profile, config: BatchConfig, models: dict[str, Any], seg0: int,
              start: np.ndarray, end: np.ndarray, spectra: list[Any] | None,
              rows: dict[str, list[Any]], timings: dict[str, float]) -> np.ndarray:
    """Append to ``rows`` (segment x track x vehicle x speed) the response RMS and ISO 2631-1
    comfort by the spectral method on each segment's own PSD; return the worst a_w
    (m/s², NaN without the comfort module) per segment. The seconds spent in the comfort
    evaluation are added to ``timings["comfort"]``."""
    resp_mod = importlib.import_module("roadvib.response.spectral")
    from roadvib.road.input_spectrum import RoadSpectrum
    comfort = _optional("roadvib.response.comfort")
    speeds = np.asarray(config.speeds_m_s)
    band = config.bands.response_cycles_per_m
    aw_max = np.full(start.size, np.nan)
    outputs = {label: [o for o in RESPONSE_OUTPUTS if o in model.output_names()]
               for label, model in models.items()}
    for j, (a, b) in enumerate(zip(start, end, strict=True)):
        if not _long_enough(a, b, config):
            continue
        road = spectra[j] if spectra is not None else window(chunk, a, b)
        for k in range(min(2, chunk.n_tracks)):
            rk = road if spectra is None else RoadSpectrum.from_psd(spectra[j], track=k)
            for label, model in models.items():
                outs = outputs[label]
                r = resp_mod.response(model, rk, speeds, outputs=outs, band=band,
                                      keep_psd=False, track=k)
                n1, n2 = r.band_cycles_per_m
                for iv, v in enumerate(speeds):
                    aw, cls = None, None
                    if comfort is not None:
                        tc = time.perf_counter()
                        f = np.geomspace(v * n1, v * n2, 1200)
                        c = comfort.spectral_comfort(model, f, v, r.road.temporal_psd(f, v))
                        # the ISO 2631-1 comfort value a_v (weighted axes with their factors) and its label
                        aw, cls = float(c.vibration_total_value_m_s2), str(c.comfort_class)
                        aw_max[j] = np.nanmax([aw_max[j], aw])
                        timings["comfort"] = timings.get("comfort", 0.0) + time.perf_counter() - tc
                    values = [seg0 + j, _TRACKS[k], float(a), float(b), label, float(v * 3.6),
                              *(float(r.rms[outs.index(o), iv]) if o in outs else None
                                for o in RESPONSE_OUTPUTS), aw, cls]
                    for col, val in zip(RESPONSE_COLUMNS, values, strict=True):
                        rows[col].append(val)
    return aw_max


def _locate(chunk: Profile, config: BatchConfig, models: dict[str, Any], start: np.ndarray,
            end: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Segments overlapping a section flagged by :func:`roadvib.decisions.locate.locate` (any vehicle,
    highest speed, left track) and the dominant wavelength (m) of the best such section."""
    loc_mod = importlib.import_module("roadvib.decisions.locate")
    flag = np.zeros(start.size, bool)
    wavelength = np.full(start.size, np.nan)
    best = np.full(start.size, -np.inf)
    lc = config.locate
    if chunk.length < lc.window_m:
        return flag, wavelength
    for model in models.values():
        res = loc_mod.locate(model, chunk, max(config.speeds_m_s), window_m=lc.window_m,
                             threshold_m_s2=lc.a_v_threshold_m_per_s2,
                             band=config.bands.response_cycles_per_m, track=0)
        for sec in res.sections:
            hit = (sec.start_m < end) & (sec.end_m > start) & (sec.score > best)
            flag |= hit
            wavelength[hit] = sec.dominant_wavelength_m
            best[hit] = sec.score
    return flag, wavelength


def _chunks(profile: Profile, config: BatchConfig, start: np.ndarray, end: np.ndarray):
    """Yield ``(index_slice, chunk_profile)``: runs of whole segments with an overlap."""
    per = round(config.chunk_length_m / config.segment_length_m)
    overlap = 3.0 * config.bands.long_wave_m[1]
    for i0 in range(0, start.size, per):
        i1 = min(start.size, i0 + per)
        a = max(profile.start, start[i0] - overlap)
        b = min(profile.end, end[i1 - 1] + overlap)
        yield slice(i0, i1), window(profile, a, b)


# ---------------------------------------------------------------------- the task
def compute_file(task: FileTask, config: BatchConfig) -> FileResult:
    """Read, check and analyse one profile file; never raises for a bad file.

    Parameters
    ----------
    task
        The input file and its labels.
    config
        The batch configuration.

    Returns
    -------
    FileResult
        ``tables["segments"]``: one row per segment with ``file, route, direction, date,
        segment, start_m, end_m, length_m, partial`` and the metric columns (units in the
        names); ``tables["response"]``: one row per segment, track, vehicle and speed. On
        failure ``error`` holds the stage (``read``, ``check``, ``iri``, ``ride``, ``long_wave``,
        ``spectrum``, ``iso8608``, ``response``, ``locate``) and the message.
    """
    t0 = time.perf_counter()
    result = FileResult(task=task)
    stage = "read"
    result.identity = input_identity(task.path)  # before reading: an edit meanwhile is caught
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            from roadvib.io import detect_format, read_profile

            t1 = time.perf_counter()
            profile = read_profile(task.path, **config.read.reader_options(detect_format(task.path)))
            if config.read.track is not None:
                profile = profile.select(config.read.track)
            t2 = time.perf_counter()
            result.timings["read"] = t2 - t1
            stage = "check"
            _check(profile, config, task)
            result.timings["check"] = time.perf_counter() - t2
            tables = _analyse(profile, config, task, result)
        result.warnings = sorted({f"{w.category.__name__}: {w.message}" for w in caught})
        result.tables = tables
    except Exception as exc:
        stage = getattr(exc, "_roadvib_stage", stage)
        if isinstance(exc, RoadvibError):
            msg = str(exc)
        elif isinstance(exc, OSError):
            msg = f"{exc.strerror or exc}"
        else:  # a bug, not the file: keep where it happened
            last = traceback.extract_tb(exc.__traceback__)[-1]
            msg = f"{type(exc).__name__}: {exc} (at {last.filename}:{last.lineno})"
        result.error = {"file": task.path, "route": task.route, "stage": stage, "message": msg}
        result.tables = None
    result.stats["seconds"] = time.perf_counter() - t0
    return result


def _analyse(profile: Profile, config: BatchConfig, task: FileTask, result: FileResult
             ) -> dict[str, pa.Table]:
    start, end = segment_grid(profile, config.segment_length_m)
    nseg = start.size
    cols: dict[str, Any] = {}

    timings = result.timings

    def staged(name: str, fn: Callable[[], Any]) -> Any:
        t = time.perf_counter()
        try:
            return fn()
        except Exception as exc:
            exc._roadvib_stage = name  # type: ignore[attr-defined]
            raise
        finally:
            timings[name] = timings.get(name, 0.0) + time.perf_counter() - t

    iri = staged("iri", lambda: _iri(profile, config, start))
    if iri is None:
        result.skipped.append("iri (roadvib.road.roughness not available)")
    else:
        cols.update(iri)
    have_ride = _optional("roadvib.road.ride_quality") is not None
    if have_ride:
        cols.update({"rn": np.full(nseg, np.nan), "pi0_in_per_mi": np.full(nseg, np.nan),
                     "localized_roughness_events": np.zeros(nseg, np.int64)})
    else:
        result.skipped.append("ride (roadvib.road.ride_quality not available)")

    have_spec = _optional("roadvib.road.spectrum") is not None
    have_resp = _optional("roadvib.response.spectral") is not None
    have_comfort = have_resp and _optional("roadvib.response.comfort") is not None
    for mod, ok in (("spectrum", have_spec), ("response", have_resp), ("comfort", have_comfort)):
        if not ok:
            result.skipped.append(f"{mod} (roadvib.{mod} not available)")
    models: dict[str, Any] = {}
    if have_resp or config.locate.enabled:
        from roadvib.vehicle.library import vehicle_from_dict

        models = {k: _cache_receptance(vehicle_from_dict(v)) for k, v in config.vehicle_specs.items()}

    lw = np.full((2, nseg), np.nan)
    aw_max = np.full(nseg, np.nan)
    iso: dict[str, list[Any]] = {}
    rows: dict[str, list[Any]] = {k: [] for k in RESPONSE_COLUMNS}
    loc_flag = np.zeros(nseg, bool)
    loc_wavelength = np.full(nseg, np.nan)
    for sl, chunk in _chunks(profile, config, start, end):
        s0, s1 = start[sl], end[sl]
        if have_ride:
            staged("ride", partial(_ride, chunk, s0, s1, cols, sl))
        vals = staged("long_wave", partial(_band_rms_mm, chunk, config.bands.long_wave_m, s0, s1))
        lw[: vals.shape[0], sl] = vals
        spectra = staged("spectrum", partial(_segment_spectra, chunk, config, s0, s1))
        if spectra is not None:
            for k, v in staged("iso8608", partial(_iso8608, spectra)).items():
                iso.setdefault(k, []).extend(v)
        if have_resp:
            aw_max[sl] = staged("response", partial(
                _response, chunk, config, models, sl.start, s0, s1, spectra, rows, timings))
        if config.locate.enabled:
            loc_flag[sl], loc_wavelength[sl] = staged("locate", partial(
                _locate, chunk, config, models, s0, s1))
        del chunk, spectra
    if "comfort" in timings:  # measured inside the response stage: report it apart
        timings["response"] -= timings["comfort"]
    t_tables = time.perf_counter()
    cols["long_wave_rms_left_mm"] = lw[0]
    cols["long_wave_rms_right_mm"] = lw[1]
    for k, v in iso.items():
        cols[k] = pa.array(v, pa.string()) if "class" in k else np.asarray(v)
    if have_comfort:
        cols["aw_max_m_per_s2"] = aw_max

    th = config.thresholds
    none = np.zeros(nseg, bool)
    cols["repair_iri"] = cols["iri_mri_m_per_km"] > th.iri_repair_m_per_km if iri else none
    cols["repair_long_wave"] = np.nanmax(lw, axis=0) > th.long_wave_repair_mm
    cols["repair_comfort"] = aw_max > th.aw_repair_m_per_s2 if have_comfort else none
    cols["repair"] = cols["repair_iri"] | cols["repair_long_wave"] | cols["repair_comfort"]
    if config.locate.enabled:
        cols["repair_locate"] = loc_flag
        cols["locate_wavelength_m"] = loc_wavelength
        cols["repair"] = cols["repair"] | loc_flag

    date = task.date or str(profile.metadata.get("date", "") or "")
    labels = {"file": task.path, "route": task.route, "direction": task.direction, "date": date}
    seg = _table(labels, nseg, {
        "segment": pa.array(np.arange(nseg, dtype=np.int32)),
        "start_m": start, "end_m": end, "length_m": end - start,
        "partial": (end - start) < config.segment_length_m * (1 - 1e-9),
        **cols,
    })
    types = {"segment": pa.int32(), "track": pa.string(), "vehicle": pa.string(),
             "comfort_class": pa.string()}
    resp = _table(labels, len(rows["segment"]), {
        k: pa.array(v, types.get(k, pa.float64())) for k, v in rows.items()})
    mri = cols.get("iri_mri_m_per_km")
    result.stats.update({
        "n_segments": nseg, "length_m": profile.length,
        "mean_iri_mri_m_per_km": None if mri is None else float(np.nanmean(mri)),
        "max_iri_mri_m_per_km": None if mri is None else float(np.nanmax(mri)),
        "n_repair_segments": int(np.count_nonzero(cols["repair"])),
    })
    timings["tables"] = time.perf_counter() - t_tables
    return {"segments": seg, "response": resp}


def _table(labels: dict[str, str], n: int, cols: dict[str, Any]) -> pa.Table:
    arrays: dict[str, Any] = {k: pa.array([v] * n, t) for (k, t), v in
                              zip(_LABEL_COLUMNS, labels.values(), strict=True)}
    for k, v in cols.items():
        arrays[k] = v if isinstance(v, pa.Array) else pa.array(np.asarray(v), from_pandas=True)
    return pa.table(arrays)
