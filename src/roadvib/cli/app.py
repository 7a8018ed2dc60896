"""The Typer application shared by every command module, and the helpers they use.

Each command group lives in its own module (``vehicle_cmds.py``, ``profile_cmds.py`` …)
and registers itself on :data:`app` at import; :mod:`roadvib.cli` imports them all.
Commands only parse, call the library, format and return an exit code.

Start-up stays light: a command module imports at its top only typer, rich and the CLI's
own modules (and ``roadvib.errors``, ``roadvib.limits``, ``roadvib.vehicle``); numpy,
``roadvib.units`` and the rest of the library are imported inside the commands, so that
``import roadvib.cli`` and every ``--help`` load no numerical back end
(``tests/test_cli_light.py``; timings: ``benchmarks/startup.py``).

Exit codes: 0 ok; 1 the analysis found problems the user asked to fail on (or a batch
had failed files); 2 bad input (file, parameter, option). A user error prints one line
``roadvib: error: …`` on stderr and no traceback (``roadvib --debug …`` shows it).
"""

from __future__ import annotations

import importlib
import json
import sys
import types
from collections.abc import Callable, Mapping
from enum import StrEnum
from pathlib import Path
from typing import Any

import typer
from typer.core import TyperCommand, TyperGroup

from roadvib.errors import RoadvibError

__all__ = [
    "DESIGN_SPEED", "EXIT_BAD_INPUT", "EXIT_FOUND_PROBLEMS", "Format", "RoadvibCommand", "RoadvibGroup", "app", "emit",
    "finish_commands", "format_option", "output_option", "quiet_option", "speed_option", "state",
]

EXIT_FOUND_PROBLEMS = 1
EXIT_BAD_INPUT = 2
#: The design speed of every command that takes one speed and is not given one (the
#: paper's design speed).
DESIGN_SPEED = "120km/h"

app = typer.Typer(
    name="roadvib",
    help=(
        "Vehicle vibration on measured roads: roughness (IRI), spectra (ISO 8608), "
        "vehicle FRFs and modes, response and comfort (ISO 2631-1), where to repair.\n\n"
        "Speeds take km/h, m/s or mph (bare number = km/h); a single --speed defaults to the "
        "design speed 120 km/h; a speed range without a step (40..130km/h) steps by 10 km/h. "
        "Lengths take m, mm, km (bare = m).\n\n"
        "Exit codes: 0 ok, 1 problems found that you asked to fail on, 2 bad input."
    ),
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)

state: dict[str, Any] = {"debug": False}


class Format(StrEnum):
    """Output formats of the commands (not every command offers every one)."""

    table = "table"
    json = "json"
    csv = "csv"
    toml = "toml"


def format_option(*choices: Format, default: Format | None = None, help: str | None = None) -> Any:
    """The ``--format`` option of a command offering only ``choices`` (first = default).

    The value reaches the command as a :class:`Format`; another value is a usage error
    naming the choices of this command.
    """
    allowed = [Format(c) for c in choices]
    first = allowed[0] if default is None else Format(default)
    names = [c.value for c in allowed]

    def check(value: str | None) -> Format | None:
        if value is None:
            return None
        if value not in names:
            raise typer.BadParameter(f"{value!r} is not one of {', '.join(names)}")
        return Format(value)

    return typer.Option(first.value, "--format", metavar="|".join(names), callback=check,
                        help=help or f"Output format: {', '.join(names)}.")


def output_option(help: str = "Write the output to this file.", *, required: bool = False,
                  metavar: str = "FILE", aliases: tuple[str, ...] = ()) -> Any:
    """``-o/--output`` (a file or, with ``metavar="DIR"``, a folder)."""
    return typer.Option(... if required else None, "-o", "--output", *aliases, metavar=metavar,
                        help=help, show_default=False)


def speed_option(help: str = "Speed (km/h, m/s, mph; bare number = km/h).") -> Any:
    """``--speed`` of a command that takes one speed: default :data:`DESIGN_SPEED`."""
    return typer.Option(DESIGN_SPEED, "--speed", metavar="SPEED",
                        help=f"{help} Default: the design speed {DESIGN_SPEED}.", show_default=False)


def quiet_option() -> Any:
    """``-q/--quiet``: no progress on stderr (also off when stderr is not a terminal)."""
    return typer.Option(False, "--quiet", "-q", help="No progress output on stderr.")


def _no_type(ctx: Any) -> None:
    return None


class _NoneFirst:
    """Typer 0.2x coercion of a parameter's value, that imports nothing for a value of None.

    Typer coerces every value through a runtime parameter that it builds on first use,
    importing pydantic (~80 ms), even a value of None that it then returns unchanged: so
    ``roadvib iri --help`` paid that import for the root group's unset ``--help`` and
    ``--install-completion``. This returns None as Typer does (``()`` for a multiple
    parameter); any other value makes Typer build its own runtime parameter, which replaces
    this one for good.
    """

    def coerce(self, value: Any, param: Any, ctx: Any) -> Any:
        if value is None:
            return () if param.multiple or param.nargs == -1 else None
        param._runtime_param = None
        return param.get_runtime_param().coerce(value, param=param, ctx=ctx)


_NONE_FIRST = _NoneFirst()


def _metavars(params: list[Any]) -> list[Any]:
    """Metavars (``FILE``, ``SPEED``…) instead of Python type names in help: flags show
    none, arguments only their name, other parameters without one their name in capitals.

    Parameters of Typer 0.2x also get :class:`_NoneFirst` coercion (no pydantic import
    for parameters that were not given)."""
    for p in params:
        if getattr(p, "_runtime_param", False) is None and hasattr(p, "get_runtime_param"):
            p._runtime_param = _NONE_FIRST
        if getattr(p, "param_type_name", "") == "argument":
            p.display_type_rich = _no_type  # FILE says it all
        if getattr(p, "metavar", None) is not None:
            continue
        if getattr(p, "is_flag", False):
            p.metavar = ""
        elif p.name:
            p.metavar = p.name.upper()
    return params


def _deferred_class(module: str, name: str) -> type:
    """A stand-in for class ``module.name``: calling it, or reading any attribute of it,
    imports ``module`` and uses the real class."""

    def real() -> Any:
        return getattr(importlib.import_module(module), name)

    class _Meta(type):
        def __getattr__(cls, attr: str) -> Any:
            return getattr(real(), attr)

    class _Deferred(metaclass=_Meta):
        def __new__(cls, *args: Any, **kwargs: Any) -> Any:
            return real()(*args, **kwargs)

    _Deferred.__name__ = _Deferred.__qualname__ = name
    _Deferred.__module__ = module
    return _Deferred


def _import_rich_help() -> None:
    """Import ``typer.rich_utils`` (the help formatter) without importing ``rich.markdown``
    and ``rich.traceback`` (markdown-it and pygments, ~40 ms of every help screen).

    The formatter imports both at its top but uses ``Markdown`` only with
    ``rich_markup_mode="markdown"`` and ``Traceback`` only for pretty exceptions, neither
    of which roadvib uses; it gets stand-ins that import the real classes when used. The
    stand-in modules are removed again, so a later ``import rich.markdown`` gets the real one.
    """
    if "typer.rich_utils" in sys.modules:
        return
    stubs = {}
    for module, name in (("rich.markdown", "Markdown"), ("rich.traceback", "Traceback")):
        if module not in sys.modules:
            stub = types.ModuleType(module)
            setattr(stub, name, _deferred_class(module, name))
            stubs[module] = stub
    sys.modules.update(stubs)
    try:
        importlib.import_module("typer.rich_utils")
    finally:
        for module, stub in stubs.items():
            if sys.modules.get(module) is stub:
                del sys.modules[module]


class RoadvibCommand(TyperCommand):
    """A Typer command whose help shows metavars, not Python type names."""

    def get_params(self, ctx: Any) -> list[Any]:
        return _metavars(super().get_params(ctx))

    def format_help(self, ctx: Any, formatter: Any) -> None:
        _import_rich_help()
        super().format_help(ctx, formatter)


class RoadvibGroup(TyperGroup):
    """A Typer group whose help shows metavars, not Python type names."""

    def get_params(self, ctx: Any) -> list[Any]:
        return _metavars(super().get_params(ctx))

    def format_help(self, ctx: Any, formatter: Any) -> None:
        _import_rich_help()
        super().format_help(ctx, formatter)


def finish_commands(typer_app: typer.Typer) -> None:
    """Give every command of ``typer_app`` (and its sub-apps) :class:`RoadvibCommand`, and
    every group :class:`RoadvibGroup`."""
    typer_app.info.cls = RoadvibGroup
    for info in typer_app.registered_commands:
        if info.cls is None or info.cls is TyperCommand:
            info.cls = RoadvibCommand
    for group in typer_app.registered_groups:
        group.cls = RoadvibGroup
        if group.typer_instance is not None:
            finish_commands(group.typer_instance)


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="Show the full traceback of errors."),
) -> None:
    state["debug"] = debug


def emit(
    data: Mapping[str, Any],
    fmt: Format | str,
    *,
    table: Callable[[], None] | None = None,
    csv: Callable[[], str] | None = None,
    output: Path | None = None,
) -> None:
    """Print (or write to ``output``) ``data`` in the chosen format.

    ``table`` prints a rich table itself; ``csv`` returns CSV text. With ``output`` and the
    table format (the default), a ``.json`` or ``.csv`` file name chooses that format.
    """
    from roadvib.serialize import to_jsonable

    fmt = Format(fmt)
    if fmt is Format.table and output is not None:  # a table is for the terminal: the file name says
        suffix = output.suffix.lower()
        if suffix == ".json":
            fmt = Format.json
        elif suffix == ".csv" and csv is not None:
            fmt = Format.csv
    if fmt is Format.json:
        text = json.dumps(to_jsonable(data), indent=2) + "\n"
    elif fmt is Format.csv:
        if csv is None:
            raise RoadvibError("--format csv is not available for this command")
        text = csv()
    elif fmt is Format.table:
        if table is None:
            raise RoadvibError("--format table is not available for this command")
        if output is not None:
            raise RoadvibError("-o/--output needs --format json or csv (or a file name ending in .json or .csv)")
        table()
        return
    else:
        raise RoadvibError(f"--format {fmt.value} is not available for this command")
    if output is None:
        sys.stdout.write(text)
    else:
        from roadvib.io.atomic import write_text_atomic

        write_text_atomic(output, text)


def fail(message: str, code: int = EXIT_BAD_INPUT) -> typer.Exit:
    """Print ``roadvib: error: message`` on stderr and return the Exit to raise."""
    typer.echo(f"roadvib: error: {message}", err=True)
    return typer.Exit(code)
