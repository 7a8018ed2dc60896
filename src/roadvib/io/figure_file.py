"""Saving figures: the format follows the file suffix, checked before any work is done."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from roadvib.errors import ParameterError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["figure_format", "save_figure", "supported_figure_formats"]


def supported_figure_formats() -> dict[str, str]:
    """Figure file suffixes (without the dot) matplotlib writes, and their description."""
    from matplotlib.backend_bases import FigureCanvasBase

    return dict(FigureCanvasBase.get_supported_filetypes())


def figure_format(path: str | Path, *, parameter: str = "--plot") -> str:
    """Format of a figure file from its suffix (no suffix: ``png``).

    Raises
    ------
    ParameterError
        Naming ``parameter`` and listing the supported suffixes, for an unknown suffix.
    """
    kind = Path(path).suffix.lstrip(".").lower() or "png"
    known = supported_figure_formats()
    if kind not in known:
        raise ParameterError(parameter, f"unknown figure format {Path(path).suffix!r} of {path}: "
                             f"use one of {', '.join('.' + k for k in sorted(known))}")
    return kind


def save_figure(fig: Figure, path: str | Path, *, dpi: int = 120, parameter: str = "--plot") -> Path:
    """Write a matplotlib figure atomically; the format follows the suffix (:func:`figure_format`)."""
    from roadvib.io.atomic import write_atomic

    kind = figure_format(path, parameter=parameter)
    return write_atomic(path, lambda tmp: fig.savefig(tmp, format=kind, dpi=dpi, bbox_inches="tight"))
