"""``roadvib figure``: the paper's figures, one by one (:mod:`roadvib.plot.paper_figures`)."""

from __future__ import annotations

import io
from pathlib import Path

import typer

from roadvib.cli.app import app
from roadvib.errors import ParameterError


@app.command(
    "figure",
    help=(
        "Draw one figure of Barbosa (2012) from the library's computation: paper-5, paper-7 "
        "(inertance FRFs at 25.6 and 120 km/h), paper-13, paper-15 (road elevations), "
        "paper-17, paper-19 (elevation PSDs), paper-23 (response PSDs at 120 km/h). The "
        "format follows the file suffix (png, svg, pdf).\n\n"
        "Example:\n\n  roadvib figure paper-23 -o fig23.png"
    ),
)
def figure_cmd(
    name: str = typer.Argument(..., help="paper-N with N in 5, 7, 13, 15, 17, 19, 23."),
    output: Path = typer.Option(..., "-o", "--output", help="Image file (.png, .svg or .pdf)."),
    seed: int = typer.Option(2012, "--seed", help="Seed of the rebuilt roads."),
) -> None:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from roadvib.io.atomic import write_bytes_atomic
    from roadvib.plot.paper_figures import PAPER_FIGURES, paper_figure

    key = name.strip().lower()
    if not key.startswith("paper-") or not key[6:].isdigit() or int(key[6:]) not in PAPER_FIGURES:
        raise ParameterError("figure", f"unknown figure {name!r}; choose from "
                             f"{', '.join(f'paper-{k}' for k in PAPER_FIGURES)}")
    fmt = output.suffix.lower().lstrip(".")
    if fmt not in ("png", "svg", "pdf"):
        raise ParameterError("--output", f"{output}: suffix must be .png, .svg or .pdf")
    fig = paper_figure(int(key[6:]), seed=seed)
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=120)
    plt.close(fig)
    write_bytes_atomic(output, buf.getvalue())
    typer.echo(f"wrote {output}")
