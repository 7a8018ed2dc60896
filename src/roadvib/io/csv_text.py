"""CSV text for every table roadvib writes, safe to open in a spreadsheet.

A cell that starts with ``=``, ``+``, ``-``, ``@``, a tab or a carriage return is read as
a formula by spreadsheet programs (CSV injection, OWASP). Text cells that start so — a
track, file or route name — are written with a leading single quote (``'=cmd``), as
OWASP recommends; numbers are written as they are (``-0.5`` stays a number, as text too). Quoting of
delimiters and quotes inside cells is the :mod:`csv` module's.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pandas import DataFrame

__all__ = ["FORMULA_PREFIXES", "csv_text", "frame_csv_text", "safe_cell"]

FORMULA_PREFIXES = ("=", "+", "-", "@", "\t", "\r")
"""First characters that make a spreadsheet read a cell as a formula."""


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def safe_cell(value: Any) -> Any:
    """``value`` with a leading ``'`` when it is text starting like a formula; numbers,
    text that reads as a number (``"-0.5"``) and ``None`` unchanged."""
    if isinstance(value, str) and value.startswith(FORMULA_PREFIXES) and not _is_number(value):
        return "'" + value
    return value


def csv_text(header: Sequence[str] | None, rows: Iterable[Sequence[Any]]) -> str:
    """CSV text (``\\n`` line ends) of a header and rows, text cells neutralised
    (:func:`safe_cell`)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    if header is not None:
        w.writerow([safe_cell(h) for h in header])
    for r in rows:
        w.writerow([safe_cell(c) for c in r])
    return buf.getvalue()


def frame_csv_text(frame: DataFrame) -> str:
    """CSV text of a pandas DataFrame (``index=False``), text cells and column names
    neutralised."""
    out = frame.copy()
    for c in out.columns:
        if getattr(out[c].dtype, "kind", "O") in "OSU":  # object or string columns
            out[c] = out[c].map(safe_cell)
    out.columns = [safe_cell(str(c)) for c in out.columns]
    return str(out.to_csv(index=False, lineterminator="\n"))
