"""``roadvib profilometer``: chord transfer function, forward model, reconstruction."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from roadvib.cli.app import Format, app, emit, format_option, output_option
from roadvib.cli.reading import ReadOptions, reads_profile
from roadvib.errors import ParameterError

__all__ = ["profilometer_app"]

profilometer_app = typer.Typer(
    name="profilometer",
    help=(
        "Chord (moving-reference) profilometers: what a device sees (transfer function, "
        "zeros), what it would read over a road, and the road recovered from its readings.\n\n"
        "Example: roadvib profilometer response --chord -1m,1m"
    ),
    no_args_is_help=True,
)
app.add_typer(profilometer_app, name="profilometer")

_CHORD_HELP = (
    "Offsets of the reference wheels from the measuring wheel, comma-separated "
    "(e.g. -1m,1m; -0.5m,1.5m; -2,-1,1,2 with --weights)."
)


def _write(profile, path: Path) -> None:
    from roadvib.io import write_profile

    # readings and reconstructions are µm-level signals: keep nanometres in text files
    opts: dict[str, Any] = {"precision": 9} if path.suffix.lower() in (".csv", ".tsv", ".txt") else {}
    write_profile(profile, path, **opts)


def _device(chord: str, weights: str | None):
    from roadvib.profilometer.measurement import parse_chord

    return parse_chord(chord, weights=weights)


@profilometer_app.command("response")
def response_cmd(
    chord: str = typer.Option(..., "--chord", metavar="OFFSETS", help=_CHORD_HELP, show_default=False),
    weights: str | None = typer.Option(None, "--weights", metavar="W,…", help="Weights of the reference wheels (sum 1)."),
    min_wavelength: str = typer.Option("0.2m", "--min-wavelength", metavar="LENGTH", help="Shortest wavelength listed."),
    max_wavelength: str = typer.Option("500m", "--max-wavelength", metavar="LENGTH", help="Longest wavelength listed."),
    points: int = typer.Option(25, "--points", metavar="N", help="Wavelengths in the table (log-spaced)."),
    fmt: str = format_option(Format.table, Format.json, Format.csv),
    output: Path | None = output_option("Write json/csv here."),
) -> None:
    """Transfer function |H|, phase and gain 1/|H| of a chord versus wavelength, and its zeros.

    Example: roadvib profilometer response --chord -1m,1m --format json
    """
    import numpy as np

    from roadvib.units import parse_length

    dev = _device(chord, weights)
    lo = parse_length(min_wavelength, name="--min-wavelength")
    hi = parse_length(max_wavelength, name="--max-wavelength")
    if not hi > lo:
        raise ParameterError("--max-wavelength", "must exceed --min-wavelength")
    if points < 2:
        raise ParameterError("--points", "need at least 2")
    from roadvib.limits import check_allocation

    check_allocation(points, 32.0 * (2 + len(dev.offsets)), parameter="--points", what="wavelengths")
    wl = np.geomspace(hi, lo, points)
    h = dev.at_wavelength(wl)
    zeros = dev.zeros(lo, hi)
    rows = [
        {"wavelength_m": float(w), "abs_h": float(abs(v)), "phase_deg": float(np.degrees(np.angle(v))),
         "gain": float(1 / abs(v)) if abs(v) > 0 else float("inf")}
        for w, v in zip(wl, h, strict=True)
    ]
    data = {
        "device": {"offsets_m": list(dev.offsets), "weights": list(dev.weights)},
        "zeros_m": [float(z) for z in zeros],
        "long_wave_zero_order": dev.long_wave_order,
        "note": "H has a zero of this order at infinite wavelength: offset and grade are not seen",
        "gain_at_100m": float(dev.gain(100.0)),
        "gain_at_500m": float(dev.gain(500.0)),
        "table": rows,
    }

    def table() -> None:
        from rich.console import Console
        from rich.table import Table

        t = Table(title=f"Chord {dev.describe()}")
        for c in ("wavelength m", "|H|", "phase °", "gain 1/|H|"):
            t.add_column(c, justify="right")
        for r in rows:
            t.add_row(f"{r['wavelength_m']:.4g}", f"{r['abs_h']:.4g}", f"{r['phase_deg']:.1f}",
                      f"{r['gain']:.4g}")
        con = Console()
        con.print(t)
        con.print("zeros (m): " + (", ".join(f"{z:.4g}" for z in zeros) or "none in range"))
        con.print(f"zero of order {dev.long_wave_order} at infinite wavelength: offset and grade "
                  f"are not observable; gain needed {dev.gain(100.0):.4g}x at 100 m, "
                  f"{dev.gain(500.0):.4g}x at 500 m")

    def csv() -> str:
        lines = ["wavelength_m,abs_h,phase_deg,gain"]
        lines += [f"{r['wavelength_m']:.6g},{r['abs_h']:.6g},{r['phase_deg']:.4f},{r['gain']:.6g}"
                  for r in rows]
        return "\n".join(lines) + "\n"

    emit(data, fmt, table=table, csv=csv, output=output)


@profilometer_app.command("measure")
@reads_profile
def measure_cmd(
    true_profile: Path = typer.Argument(..., help="True road profile file.", show_default=False),
    chord: str = typer.Option(..., "--chord", metavar="OFFSETS", help=_CHORD_HELP, show_default=False),
    weights: str | None = typer.Option(None, "--weights", metavar="W,…", help="Weights of the reference wheels (sum 1)."),
    noise: str = typer.Option("0m", "--noise", metavar="LENGTH", help="RMS of white reading noise added (e.g. 1e-5m)."),
    seed: int = typer.Option(0, "--seed", metavar="N", help="Seed of the noise."),
    output: Path = output_option("Readings file (.csv …).", required=True),
    *,
    read: ReadOptions,
) -> None:
    """What the chord would read towed over TRUE_PROFILE (readings only where every wheel is
    on the profile, so the record is shorter by the device's overhangs).

    Example: roadvib profilometer measure road.csv --chord -1m,1m --noise 1e-5m -o readings.csv
    """
    from roadvib.profilometer.measurement import measure
    from roadvib.units import parse_length

    dev = _device(chord, weights)
    sigma = parse_length(noise, name="--noise", positive=False)
    prof = read.read(true_profile)
    readings = measure(prof, dev, noise=sigma, seed=seed)
    _write(readings, output)
    typer.echo(f"{readings.n_samples} readings {readings.start:g}…{readings.end:g} m -> {output}")


@profilometer_app.command("reconstruct")
@reads_profile(exclude=("resample",))
def reconstruct_cmd(
    readings: Path = typer.Argument(..., help="Chord readings file.", show_default=False),
    chord: str = typer.Option(..., "--chord", metavar="OFFSETS", help=_CHORD_HELP, show_default=False),
    weights: str | None = typer.Option(None, "--weights", metavar="W,…", help="Weights of the reference wheels (sum 1)."),
    min_wavelength: str = typer.Option("0.2m", "--min-wavelength", metavar="LENGTH", help="Shortest wavelength recovered."),
    max_wavelength: str = typer.Option("100m", "--max-wavelength", metavar="LENGTH", help="Longest wavelength recovered (up to 500 m and more with a record >= 4x as long)."),
    noise: str = typer.Option("1e-5m", "--noise", metavar="LENGTH", help="RMS of the reading noise; sets the regularisation."),
    method: str = typer.Option("wiener", "--method", metavar="wiener|tikhonov",
                               help="wiener (reference ISO 8608 PSD) or tikhonov."),
    epsilon: float | None = typer.Option(None, "--epsilon", metavar="EPS", help="Tikhonov constant (default from --noise)."),
    reference_class: str = typer.Option("A", "--reference-class", metavar="CLASS",
                                        help="ISO 8608 class of the Wiener reference road PSD."),
    resample: str | None = typer.Option(None, "--resample", metavar="DX",
                                        help="Spacing of the reconstructed profile, e.g. 0.5m (paper)."),
    resample_method: str = typer.Option("anti-alias", "--resample-method", metavar="anti-alias|average",
                                        help="anti-alias or average."),
    output: Path = output_option("Reconstructed profile file.", required=True),
    fmt: str = format_option(Format.table, Format.json, help="Summary format: table or json."),
    *,
    read: ReadOptions,
) -> None:
    """Recover the road elevation from chord READINGS by band-limited regularised deconvolution.

    Offset and grade are not observable by a chord (double zero of H at infinite
    wavelength): the result has them set to zero. Zeros of H inside the band are
    regularised and reported as stop bands; results within the reported edge of each
    end are less reliable.

    Example: roadvib profilometer reconstruct readings.csv --chord -1m,1m --max-wavelength 100m --noise 1e-5m --resample 0.5m -o profile.csv
    """
    from roadvib.profilometer.reconstruct import reconstruct
    from roadvib.standards.iso_8608 import gd_n0_of_class
    from roadvib.units import parse_length

    dev = _device(chord, weights)
    if method not in ("wiener", "tikhonov"):
        raise ParameterError("--method", f"unknown {method!r} (wiener, tikhonov)")
    if resample_method not in ("anti-alias", "average"):
        raise ParameterError("--resample-method", f"unknown {resample_method!r} (anti-alias, average)")
    data_in = read.read(readings, on_gaps="keep")
    rec = reconstruct(
        data_in, dev,
        min_wavelength=parse_length(min_wavelength, name="--min-wavelength"),
        max_wavelength=parse_length(max_wavelength, name="--max-wavelength"),
        noise=parse_length(noise, name="--noise", positive=False),
        method=method,  # type: ignore[arg-type]
        epsilon=epsilon,
        reference_gd_n0=gd_n0_of_class(reference_class),
        resample=None if resample is None else parse_length(resample, name="--resample"),
        resample_method=resample_method,  # type: ignore[arg-type]
    )
    _write(rec.profile, output)
    s = rec.to_dict()
    s["output"] = str(output)

    def table() -> None:
        from rich.console import Console

        con = Console()
        con.print(f"reconstructed {s['n_samples']} samples at {s['dx_m']:g} m -> {output}")
        con.print(f"band {s['band_m'][0]:g}–{s['band_m'][1]:g} m (tapering to "
                  f"{s['band_taper_to_m'][0]:g}–{s['band_taper_to_m'][1]:g} m), {s['regularisation']}, "
                  f"noise {s['noise_m']:g} m, gain at max wavelength {s['gain_at_max_wavelength']:.4g}x")
        con.print(f"predicted noise in result: {s['predicted_noise_rms_m'] * 1e3:.3g} mm RMS")
        if not s["stop_bands_m"]:
            con.print("no zeros of H in the band")
        else:
            con.print("zeros of H in band (recovered < 50 %): " + ", ".join(
                f"{z:.4g} m ({lo:.4g}–{hi:.4g})" for z, lo, hi in s["stop_bands_m"]))
        con.print(f"ends: {s['edge_m']:g} m at each end less reliable; valid "
                  f"{s['valid_range_m'][0]:.2f}–{s['valid_range_m'][1]:.2f} m")
        if s["resample"]:
            con.print(f"resampled: {s['resample']}")
        con.print(f"note: {s['unobservable']}")

    emit(s, fmt, table=table)
