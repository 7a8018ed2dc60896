"""``roadvib coherence``: left/right coherence of a measured two-track profile."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

from roadvib.cli.app import Format, app, emit, format_option, output_option
from roadvib.cli.reading import ReadOptions, reads_profile
from roadvib.errors import ParameterError

__all__ = ["coherence_cmd"]

_BANDS = (100.0, 50.0, 20.0, 10.0, 5.0, 2.0, 1.0, 0.5)


@app.command("coherence")
@reads_profile(exclude=("track",))
def coherence_cmd(
    file: Path = typer.Argument(..., help="Profile file with two tracks (CSV/TXT, ERD, CRG)."),
    tracks: str = typer.Option("0,1", "--tracks", metavar="A,B",
                               help="The two tracks, names or indices, e.g. left,right."),
    segment: str | None = typer.Option(None, "--segment", metavar="LENGTH",
                                       help="Welch segment length, e.g. 200m (default L/8)."),
    track_width: str | None = typer.Option(
        None, "--track-width", metavar="LENGTH",
        help="Also give the isotropic-road model for this track width, e.g. 1.5m."),
    fmt: str = format_option(Format.table, Format.json),
    output: Path | None = output_option("Write the JSON here."),
    plot: Path | None = typer.Option(None, "--plot", metavar="FILE",
                                     help="Save a coherence-vs-wavelength figure (PNG/SVG)."),
    *,
    read: ReadOptions,
) -> None:
    """Coherence of the left and right wheel paths versus wavelength (Welch in space).

    γ² = |S_lr|² / (S_ll S_rr): 1 where both tracks share the same waves (long waves),
    falling towards 0 for waves shorter than about the track width.

    Example: roadvib coherence survey.csv --tracks left,right --segment 200m --plot coh.png
    """
    import numpy as np

    from roadvib.road.coherence import TwoTrackSpectrum, two_track_spectrum
    from roadvib.units import parse_length

    names = [t.strip() for t in tracks.split(",")]
    if len(names) != 2:
        raise ParameterError("--tracks", f"give two tracks separated by a comma, got {tracks!r}")
    sel = [int(t) if t.isdigit() else t for t in names]
    seg = None if segment is None else parse_length(segment, name="--segment")
    profile = read.read(file)
    if profile.n_tracks < 2:
        raise ParameterError("file", f"{file.name} has one track ({profile.track_names[0]}); the coherence of the "
                             "left and right wheel paths needs a profile with two tracks")
    spec = two_track_spectrum(profile, tracks=sel, segment_length_m=seg)
    model = None
    if track_width is not None:
        B = parse_length(track_width, name="--track-width")
        gd = float(np.median(np.sqrt(spec.S[0, 0].real * spec.S[1, 1].real) * (spec.n / 0.1) ** 2))
        model = TwoTrackSpectrum.from_iso8608(gd, spec.n, track_width_m=B)
    if plot is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from roadvib.plot.coherence import plot_coherence

        ax = plot_coherence(spec, model=model, label=profile.name or "measured")
        from roadvib.io.figure_file import save_figure

        save_figure(ax.figure, plot, dpi=120)
        plt.close(ax.figure)
    data = {"profile": profile.name, "dx_m": profile.dx, "length_m": profile.length, **spec.to_dict()}
    if model is not None:
        data["isotropic_model"] = {"track_width_m": B, "coherence": model.coherence}

    def table() -> None:
        t = Table(title=f"left/right coherence of {profile.name} ({spec.track_names[0]}/{spec.track_names[1]},"
                        f" {spec.segments} segments)")
        t.add_column("wavelength, m", justify="right")
        t.add_column("coherence γ²", justify="right")
        t.add_column("phase, deg", justify="right")
        if model is not None:
            t.add_column("isotropic model", justify="right")
        lam = spec.wavelength_m
        for band in _BANDS:
            if band > lam.max() or band < lam.min():
                continue
            k = int(np.argmin(np.abs(np.log(lam / band))))
            row = [f"{lam[k]:.2f}", f"{spec.coherence[k]:.3f}", f"{np.degrees(np.angle(spec.S[0, 1, k])):.0f}"]
            if model is not None:
                row.append(f"{model.coherence[k]:.3f}")
            t.add_row(*row)
        Console().print(t)

    emit(data, fmt, table=table, output=output)
