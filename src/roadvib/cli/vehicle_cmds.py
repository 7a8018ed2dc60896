"""``roadvib vehicle list|show``, ``roadvib modes``, ``roadvib frf``."""

from __future__ import annotations

import io
from enum import StrEnum
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

from roadvib.cli.app import Format, app, emit, format_option, output_option, speed_option
from roadvib.cli.tables import print_grid
from roadvib.errors import ParameterError
from roadvib.limits import check_allocation
from roadvib.vehicle import DEFAULT_VEHICLE

vehicle_app = typer.Typer(
    help="Built-in vehicles and vehicle TOML files.", no_args_is_help=True
)
app.add_typer(vehicle_app, name="vehicle")

VEHICLE_HELP = f"Built-in vehicle name (see `roadvib vehicle list`) or a vehicle TOML file. Default {DEFAULT_VEHICLE}."


class FRFKindOption(StrEnum):
    receptance = "receptance"
    inertance = "inertance"


@vehicle_app.command("list")
def vehicle_list(
    fmt: str = format_option(Format.table, Format.json),
) -> None:
    """List the built-in vehicles.

    Example: roadvib vehicle list --format json
    """
    from roadvib.vehicle import BUILTIN_VEHICLES, builtin_vehicle
    rows = []
    for name in sorted(BUILTIN_VEHICLES):
        v = builtin_vehicle(name)
        rows.append({"name": name, "model": v.model_type, "description": v.description})

    def table() -> None:
        t = Table()
        t.add_column("name", no_wrap=True, min_width=max(len(r["name"]) for r in rows))
        t.add_column("model", no_wrap=True, min_width=max(len(r["model"]) for r in rows))
        t.add_column("description", ratio=1)
        for r in rows:
            t.add_row(r["name"], r["model"], r["description"])
        Console().print(t)

    emit({"vehicles": rows}, fmt, table=table)


@vehicle_app.command("show")
def vehicle_show(
    name: str = typer.Argument(DEFAULT_VEHICLE, metavar="VEHICLE", help=VEHICLE_HELP),
    fmt: str = format_option(Format.toml, Format.json, help="toml (an editable template) or json."),
    output: Path | None = output_option(),
) -> None:
    """Show a vehicle's parameters; `--format toml` prints a template to edit.

    Example: roadvib vehicle show barbosa2012 --format toml -o mycar.toml
    """
    from roadvib.vehicle import load_vehicle, vehicle_to_toml
    from roadvib.vehicle.library import vehicle_to_dict

    v = load_vehicle(name)
    if fmt is Format.toml:
        text = vehicle_to_toml(v)
        if output is None:
            typer.echo(text, nl=False)
        else:
            from roadvib.io.atomic import write_text_atomic

            write_text_atomic(output, text)
        return
    emit(vehicle_to_dict(v), fmt, output=output)


@app.command("modes")
def modes_cmd(
    vehicle: str = typer.Option(DEFAULT_VEHICLE, "--vehicle", metavar="VEHICLE", help=VEHICLE_HELP),
    fmt: str = format_option(Format.table, Format.json),
    output: Path | None = output_option("Write the json to this file."),
) -> None:
    """Modal analysis: natural frequencies, damping ratios and mode shapes.

    `undamped_hz` is |λ|/2π (MATLAB damp's Wn, the paper's Table 3 frequency column),
    `damped_hz` is Im λ/2π.

    Example: roadvib modes --vehicle barbosa2012 --format json
    """
    import numpy as np

    from roadvib.vehicle import load_vehicle
    v = load_vehicle(vehicle)
    modes = v.modes()
    data = {"vehicle": v.name, "modes": [m.to_dict() for m in modes]}

    def table() -> None:
        con = Console()
        t = Table(title=f"Modes of {v.name}")
        for col in ("#", "label", "undamped Hz", "damped Hz", "damping ratio"):
            t.add_column(col, justify="left" if col == "label" else "right")
        for i, m in enumerate(modes, 1):
            t.add_row(str(i), m.label, f"{m.undamped_hz:.3f}", f"{m.damped_hz:.3f}", f"{m.damping_ratio:.3f}")
        con.print(t)
        cols = [(f"mode {i}", [f"{abs(c):.3f}∠{np.degrees(np.angle(c)):+.0f}°" for c in m.shape])
                for i, m in enumerate(modes, 1)]
        print_grid(con, "Mode shapes (magnitude ∠ phase)", "DOF", list(v.dof_names), cols)

    emit(data, fmt, table=table, output=output)


@app.command("frf")
def frf_cmd(
    speed: str = speed_option("Speed: 120km/h, 33.3m/s, 75mph (bare = km/h)."),
    vehicle: str = typer.Option(DEFAULT_VEHICLE, "--vehicle", metavar="VEHICLE", help=VEHICLE_HELP),
    fmin: float = typer.Option(0.1, "--fmin", metavar="HZ", help="Lowest frequency, Hz."),
    fmax: float = typer.Option(30.0, "--fmax", metavar="HZ", help="Highest frequency, Hz."),
    points: int = typer.Option(2000, "--points", metavar="N", help="Number of log-spaced frequencies."),
    outputs: str = typer.Option("heave,pitch", "--outputs", metavar="NAMES",
                                help="Comma-separated outputs (see the vehicle's docs)."),
    kind: FRFKindOption = typer.Option(FRFKindOption.receptance, "--kind", metavar="receptance|inertance",
                                       help="receptance (H) or inertance (ω²H)."),
    fmt: str = format_option(Format.csv, Format.json),
    output: Path | None = output_option(),
) -> None:
    """Frequency response of vehicle outputs to the road profile, rear input delayed by L/V.

    Example: roadvib frf --speed 120km/h --outputs heave,pitch --kind inertance --format json
    """
    import numpy as np

    from roadvib.units import parse_speed
    from roadvib.vehicle import load_vehicle
    v = load_vehicle(vehicle)
    vs = parse_speed(speed, name="--speed")
    if not (0 < fmin < fmax):
        raise ParameterError("--fmin/--fmax", f"need 0 < fmin < fmax, got {fmin} and {fmax}")
    if points < 2:
        raise ParameterError("--points", f"need at least 2, got {points}")
    check_allocation(points, 64.0, parameter="--points", what="frequency points")
    names = [o.strip() for o in outputs.split(",") if o.strip()]
    f = np.geomspace(fmin, fmax, points)
    res = v.frf(f, [vs], names, kind=kind.value)

    def csv() -> str:
        buf = io.StringIO()
        cols = ["frequency_hz"] + [f"{n}_{p}" for n in names for p in ("magnitude", "phase_deg")]
        data = [f] + [a for n in names for a in (res.magnitude(n)[0], res.phase_deg(n)[0])]
        buf.write(",".join(cols) + "\n")
        np.savetxt(buf, np.column_stack(data), delimiter=",", fmt="%.10g")
        return buf.getvalue()

    emit(res.to_dict(0), fmt, csv=csv, output=output)
