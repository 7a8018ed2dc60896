"""Text files in whole-line blocks, for the streaming reader (:mod:`roadvib.io.stream`):
splitting a file into blocks that end at a line break, and finding the data lines of a
block (not blank, not a comment) with their byte ranges, vectorised over the block."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["data_lines", "ends_with_newline", "whole_line_blocks"]

_NOT_PLAIN = np.zeros(256, bool)
_NOT_PLAIN[[9, 10, 11, 12, 13, 32]] = True


def data_lines(block: bytes, comment: bytes) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Indices (0-based, among the block's lines) of the lines of ``block`` that hold data
    (not blank, not a comment; ``block`` is whole lines), and the byte ranges
    ``[starts, ends)`` of all its lines (line breaks excluded)."""
    a = np.frombuffer(block, np.uint8)
    if not a.size:
        return np.empty(0, np.intp), np.empty(0, np.intp), np.empty(0, np.intp)
    nl = np.flatnonzero(a == 10)
    starts = np.concatenate(([0], nl + 1))
    ends = np.concatenate((nl, [a.size]))
    if starts[-1] == a.size:  # nothing after the final line break
        starts, ends = starts[:-1], ends[:-1]
    lens = ends - starts
    first = a[np.minimum(starts, a.size - 1)]
    odd_byte = _NOT_PLAIN[first]
    if comment:
        odd_byte |= first == comment[0]
    keep = (lens > 0) & ~odd_byte
    for j in np.flatnonzero((lens > 0) & odd_byte).tolist():
        t = block[starts[j] : ends[j]].strip()
        keep[j] = bool(t) and not (comment and t.startswith(comment))
    return np.flatnonzero(keep), starts, ends


def whole_line_blocks(fh: Any, block_bytes: int) -> Iterator[bytes]:
    """Blocks of whole lines from the open binary file (the last may lack a final line
    break)."""
    carry = b""
    while chunk := fh.read(block_bytes):
        buf = carry + chunk
        cut = buf.rfind(b"\n") + 1
        if cut == 0:
            carry = buf
            continue
        yield buf[:cut]
        carry = buf[cut:]
    if carry:
        yield carry


def ends_with_newline(path: Path) -> bool:
    """Whether the file is empty or its last byte is a line break."""
    with open(path, "rb") as fh:
        fh.seek(0, 2)
        if fh.tell() == 0:
            return True
        fh.seek(-1, 2)
        return fh.read(1) in (b"\n", b"\r")
