"""Reading TOML input files (vehicles, batch configurations, tuning bounds) with errors that
name the file.

References
----------
.. [1] TOML v1.0.0, https://toml.io/en/v1.0.0 (read by :mod:`tomllib`).
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from roadvib.errors import InputFileError

__all__ = ["read_toml"]


def read_toml(path: str | Path, *, not_found: str = "file not found") -> dict[str, Any]:
    """Read a UTF-8 TOML file into a dictionary.

    Parameters
    ----------
    path
        The file.
    not_found
        Message when the file does not exist.

    Returns
    -------
    dict
        The parsed document.

    Raises
    ------
    InputFileError
        The file is missing, not UTF-8 text, or not valid TOML (the message says which).
    """
    p = Path(path)
    try:
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputFileError(p, not_found) from None
    except tomllib.TOMLDecodeError as exc:
        raise InputFileError(p, f"not valid TOML: {exc}") from None
    except UnicodeDecodeError:
        raise InputFileError(p, "not a UTF-8 text file") from None
