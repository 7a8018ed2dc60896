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
    """Parse ``buf[start:]`` (bytes as uint8, the last a line break ``\\n``: it stops
    every scan, so no byte is read past the end) into ``out`` (``(n_columns, rows)``, one
    row per column); the number of lines read, or ``-1`` when the text is not plain (see
    the module) or holds more lines than ``out`` has room for."""
    pow10 = _POW10
    ncol = out.shape[0]
    cap = out.shape[1]
    n = buf.size
    if n == 0 or buf[n - 1] != 10:
        return -1
    last = ncol - 1
    zero = np.uint8(48)
    ten = np.uint8(10)
    i = start
    row = 0
    while i < n:
        if row >= cap:
            return -1
        col = 0
        while True:
            c = buf[i]
            neg = c == 45  # '-'
            if neg:
                i += 1
                c = buf[i]
            m = np.int64(0)
            a = i
            while np.uint8(c - zero) < ten:  # a digit (uint8 wraps below '0')
                m = m * 10 + np.int64(c - zero)
                i += 1
                c = buf[i]
            nd = i - a
            if nd == 0:
                return -1
            e = 0
            if c == dec:
                i += 1
                c = buf[i]
                b = i
                while np.uint8(c - zero) < ten:
                    m = m * 10 + np.int64(c - zero)
                    i += 1
                    c = buf[i]
                e = i - b
                if e == 0:
                    return -1
            if nd + e > 18 or e > 22 or m > _MAX_MANTISSA:
                return -1
            v = m / pow10[e]
            out[col, row] = -v if neg else v
            i += 1  # past the byte after the number
            if col == last:
                if c == 13:  # '\r\n'
                    if buf[i] != 10:
                        return -1
                    i += 1
                elif c != 10:
                    return -1
                break
            if c != delim:
                return -1
            col += 1
        row += 1
    return row
