"""Numba kernel reading plain delimited numbers (private; see :mod:`roadvib.io.delimited`).

:func:`parse_plain` reads the common case of a profile file straight from its bytes: every
line holds ``n_columns`` cells separated by one delimiter byte, every cell is a plain
decimal number ``-?[0-9]+([.,][0-9]+)?`` (the file's decimal mark), lines end in ``\\n`` or
``\\r\\n``. Each number is ``m / 10**e`` with the integer ``m`` of its digits
(``m <= 2**53``, exact as a double) and ``e <= 22`` its decimals (``10**e`` exact): one
correctly rounded division, the correctly rounded value of the decimal text, the same
double :func:`float` and :func:`pyarrow.csv.read_csv` give. Anything else (an empty cell,
``NaN``, quotes, spaces, an exponent, more digits, a blank or comment line, a wrong
number of cells) makes the kernel give up (``-1``) and the caller reads the file with
the general parsers, which name the problem.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["data_rows", "parse_plain"]

_POW10 = np.array([10.0**k for k in range(23)])
_MAX_MANTISSA = 2**53


@njit(cache=True)
def data_rows(buf, start):  # pragma: no cover - compiled
    """Lines of ``buf[start:]``: its line breaks, plus one when it ends without one."""
    n = np.int64(0)
    b = buf[start:]
    for i in range(b.size):  # written so that LLVM vectorises it
        n += np.int64(b[i] == np.uint8(10))
    if buf.size > start and buf[buf.size - 1] != 10:
        n += 1
    return n


@njit(cache=True)
def parse_plain(buf, start, delim, dec, out):  # pragma: no cover - compiled
    """Parse ``buf[start:]`` (bytes as uint8) into ``out`` (``(n_columns, rows)``, one row
    per column); the number of lines read, or ``-1`` when the text is not plain (see the
    module) or holds more lines than ``out`` has room for."""
    pow10 = _POW10
    ncol = out.shape[0]
    cap = out.shape[1]
    n = buf.size
    i = start
    row = 0
    while i < n:
        if row >= cap:
            return -1
        for col in range(ncol):
            neg = False
            if i < n and buf[i] == 45:  # '-'
                neg = True
                i += 1
            m = np.int64(0)
            nd = 0
            while i < n:
                d = np.int64(buf[i]) - 48
                if d < 0 or d > 9:
                    break
                m = m * 10 + d
                nd += 1
                i += 1
            if nd == 0:
                return -1
            e = 0
            if i < n and buf[i] == dec:
                i += 1
                while i < n:
                    d = np.int64(buf[i]) - 48
                    if d < 0 or d > 9:
                        break
                    m = m * 10 + d
                    nd += 1
                    e += 1
                    i += 1
                if e == 0:
                    return -1
            if nd > 18 or e > 22 or m > _MAX_MANTISSA:
                return -1
            v = m / pow10[e]
            out[col, row] = -v if neg else v
            if col < ncol - 1:
                if i >= n or buf[i] != delim:
                    return -1
                i += 1
            elif i < n:
                if buf[i] == 13:
                    i += 1
                    if i >= n or buf[i] != 10:
                        return -1
                elif buf[i] != 10:
                    return -1
                i += 1
        row += 1
    return row
