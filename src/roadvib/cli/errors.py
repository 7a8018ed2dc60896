"""The exception classes of the installed Typer (and Click) that :func:`roadvib.cli.main`
turns into one line on stderr, and the formatting of that line.

Typer 0.2x raises the classes of the Click it bundles (``typer._click``, based on
``typer.TyperException``); older Typer releases raise those of the ``click`` package.
Both sets are collected here so that a Typer release that changes its base classes
cannot bring tracebacks back silently (the misuse matrix test runs on every command).
"""

from __future__ import annotations

import difflib
import importlib
import re
import sys
from typing import Any

__all__ = ["ABORT_TYPES", "EXIT_TYPES", "HELP_TYPES", "USAGE_TYPES", "error_line", "usage_line"]


def _classes(*dotted: str) -> tuple[type[BaseException], ...]:
    """The classes named ``module:Class`` that exist in the installed packages.

    A module of the ``click`` package counts only when ``click`` is already imported: a
    Typer that raises Click's classes imports Click itself (the Typer modules are looked
    up first), and one that bundles its own Click does not need it (~10 ms at start-up).
    """
    found: list[type[BaseException]] = []
    for name in dotted:
        mod, _, cls = name.partition(":")
        if mod.partition(".")[0] == "click" and "click" not in sys.modules:
            continue
        try:
            obj = getattr(importlib.import_module(mod), cls)
        except (ImportError, AttributeError):
            continue
        if isinstance(obj, type) and issubclass(obj, BaseException) and obj not in found:
            found.append(obj)
    return tuple(found)


#: "a group called with no command": print its help.
HELP_TYPES = _classes("typer._click.exceptions:NoArgsIsHelpError", "click.exceptions:NoArgsIsHelpError")
#: every error Typer/Click raise for a bad command line (and ``typer.BadParameter`` from ours).
USAGE_TYPES = _classes("typer:TyperException", "typer._click.exceptions:ClickException",
                       "click.exceptions:ClickException")
#: a normal exit with a code (``typer.Exit``, ``--help``).
EXIT_TYPES = _classes("typer:Exit", "typer.exceptions:Exit", "click.exceptions:Exit")
#: Ctrl-C / EOF at a prompt.
ABORT_TYPES = _classes("typer:Abort", "typer.exceptions:Abort", "click.exceptions:Abort")


def error_line(message: str) -> str:
    """``roadvib: error: MESSAGE`` on one line (inner line breaks become spaces)."""
    text = " ".join(part.strip() for part in str(message).splitlines() if part.strip())
    return f"roadvib: error: {text}"


def usage_line(exc: Any) -> str:
    """One line for a Typer/Click usage error, with the command, a "did you mean" for a
    mistyped command, and where to get help."""
    msg = exc.format_message() if hasattr(exc, "format_message") else str(exc)
    if msg.startswith("Got unexpected extra argument"):
        msg += "; quote an option value that contains spaces"
    ctx = getattr(exc, "ctx", None)
    m = re.match(r"No such command '([^']*)'", msg)
    if m and "Did you mean" not in msg and ctx is not None:
        close = difflib.get_close_matches(m.group(1), ctx.command.list_commands(ctx), n=1)
        if close:
            msg = f"No such command '{m.group(1)}'. Did you mean '{close[0]}'?"
    path = getattr(ctx, "command_path", None) if ctx is not None else None
    if path:
        msg += f" (see '{path} --help')"
    return error_line(msg)
