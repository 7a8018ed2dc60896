"""Property tests: random and mutated inputs either parse or raise a RoadvibError."""

from __future__ import annotations

import tempfile
import warnings
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from roadvib.errors import RoadvibError
from roadvib.io import read_profile
from roadvib.profile import Profile
from roadvib.profile.quality import DataWarning

SETTINGS = settings(max_examples=120, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def _try(data: bytes, suffix: str, **options: object) -> None:
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / f"f{suffix}"
        f.write_bytes(data)
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # numpy RuntimeWarnings etc. would be bugs
            warnings.simplefilter("ignore", DataWarning)
            try:
                p = read_profile(f, **options)  # type: ignore[arg-type]
            except RoadvibError:
                return
        assert isinstance(p, Profile)
        assert p.n_samples >= 2 and p.dx > 0


def _valid_csv() -> bytes:
    rng = np.random.default_rng(0)
    rows = "".join(f"{0.25 * i:.2f},{v:.5f},{w:.5f}\n" for i, (v, w) in
                   enumerate(rng.normal(0, 0.002, (12, 2))))
    return ("distance_m,left_m,right_m\n" + rows).encode()


def _valid_erd() -> bytes:
    body = "".join(f"{i * 0.1:.3f} {-i * 0.2:.3f}\n" for i in range(10))
    return ("ERDFILEV2.00\n     2,      10,     -1,      1,      4,   0.2500,     -1,\n"
            "TITLE   t\nUNITSNAMmm      mm\nXUNITS  m\nEND\n" + body).encode()


def _valid_crg() -> bytes:
    return Path(__file__).parent.joinpath("data/real/opencrg-belgian-block/handmade_straight_SYNTHETIC.crg"
                ).read_bytes() if Path(__file__).parent.joinpath("data/real").exists() else b""


@st.composite
def mutated(draw: st.DrawFn, base: bytes) -> bytes:
    data = bytearray(base)
    for _ in range(draw(st.integers(1, 6))):
        if not data:
            break
        op = draw(st.sampled_from(["flip", "delete", "insert", "truncate", "dup"]))
        i = draw(st.integers(0, len(data) - 1))
        if op == "flip":
            data[i] = draw(st.sampled_from(list(b"0123456789.,;-+eE \t\nabcNn#\x00\xff")))
        elif op == "delete":
            del data[i : i + draw(st.integers(1, 8))]
        elif op == "insert":
            data[i:i] = draw(st.binary(min_size=1, max_size=6))
        elif op == "truncate":
            del data[i:]
        else:
            j = draw(st.integers(i, min(len(data), i + 40)))
            data[j:j] = data[i:j]
    return bytes(data)


@SETTINGS
@given(st.binary(max_size=300))
def test_random_bytes_delimited(data: bytes) -> None:
    _try(data, ".csv")


@SETTINGS
@given(st.text(alphabet="0123456789.,;- \t\neE#nax", max_size=200))
def test_random_text_delimited(text: str) -> None:
    _try(text.encode(), ".txt")
    _try(text.encode(), ".csv", decimal=",")


@SETTINGS
@given(mutated(_valid_csv()))
def test_mutated_csv(data: bytes) -> None:
    _try(data, ".csv")
    _try(data, ".csv", fill_gaps=1.0, resample_dx=0.25)


@SETTINGS
@given(mutated(_valid_erd()))
def test_mutated_erd(data: bytes) -> None:
    _try(data, ".erd")


@SETTINGS
@given(st.binary(max_size=200))
def test_random_bytes_erd(data: bytes) -> None:
    _try(b"ERDFILEV2.00\n" + data, ".erd")


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated(_valid_crg()))
def test_mutated_crg(data: bytes) -> None:
    _try(data, ".crg", tracks="centre")


@SETTINGS
@given(mutated(_valid_csv()))
def test_mutated_csv_fast_path(data: bytes) -> None:
    from roadvib.io import delimited

    old = delimited._FAST_MIN_BYTES
    delimited._FAST_MIN_BYTES = 0  # the pyarrow / numpy paths used for big files
    try:
        _try(data, ".csv")
        _try(data.replace(b",", b" "), ".txt")
    finally:
        delimited._FAST_MIN_BYTES = old
