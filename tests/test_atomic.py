"""Atomic writes: whole file or nothing under the final name, mode from the umask."""

from __future__ import annotations

import os
import stat
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from roadvib.io.atomic import write_atomic, write_bytes_atomic, write_text_atomic


@pytest.fixture(params=[0o022, 0o077, 0o002])
def umask(request: pytest.FixtureRequest) -> Iterator[int]:
    old = os.umask(request.param)
    try:
        yield request.param
    finally:
        os.umask(old)


def _mode(p: Path) -> int:
    return stat.S_IMODE(p.stat().st_mode)


def _reference_mode(tmp_path: Path) -> int:
    """The mode ``open(path, "w")`` gives a new file under the current umask."""
    ref = tmp_path / "reference.txt"
    ref.write_text("x")
    return _mode(ref)


def test_text_bytes_and_writer_files_honour_the_umask(tmp_path: Path, umask: int) -> None:
    expected = 0o666 & ~umask
    assert _reference_mode(tmp_path) == expected
    a = write_text_atomic(tmp_path / "out" / "a.json", "{}\n")
    b = write_bytes_atomic(tmp_path / "out" / "b.bin", b"\x00\x01")
    c = write_atomic(tmp_path / "out" / "c.txt", lambda p: p.write_text("hello"))
    for f in (a, b, c):
        assert _mode(f) == expected, (f, oct(_mode(f)), oct(expected))
    assert a.read_text() == "{}\n" and b.read_bytes() == b"\x00\x01" and c.read_text() == "hello"
    if umask == 0o022:
        assert expected == 0o644
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.json", "b.bin", "c.txt"]


def test_outputs_of_the_library_honour_the_umask(tmp_path: Path, umask: int) -> None:
    # a profile file, an ERD file and a Parquet table of the batch store all go through the
    # atomic writer
    import pyarrow as pa

    from roadvib import Profile
    from roadvib.batch.store import _parquet_bytes, _write_parquet
    from roadvib.io import write_profile

    expected = 0o666 & ~umask
    prof = Profile(elevation=np.linspace(0.0, 0.01, 50), dx=0.25, name="t")
    paths = [write_profile(prof, tmp_path / "p.csv"), write_profile(prof, tmp_path / "p.erd")]
    _write_parquet(tmp_path / "t.parquet", _parquet_bytes(pa.table({"x": [1.0, 2.0]})))
    paths.append(tmp_path / "t.parquet")
    for p in paths:
        assert _mode(Path(p)) == expected, (p, oct(_mode(Path(p))))


def test_a_failing_writer_leaves_the_old_file_and_no_temporary(tmp_path: Path) -> None:
    target = tmp_path / "r.txt"
    write_text_atomic(target, "old")

    def half(p: Path) -> None:
        p.write_text("half a fi")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError, match="disk full"):
        write_atomic(target, half)
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["r.txt"]


def test_the_temporary_file_is_in_the_destination_folder(tmp_path: Path) -> None:
    seen: list[Path] = []

    def writer(p: Path) -> None:
        seen.append(p)
        assert p.exists() and p.stat().st_size == 0
        p.write_text("x")

    write_atomic(tmp_path / "sub" / "f.txt", writer)
    assert seen[0].parent == tmp_path / "sub" and seen[0].name.startswith(".f.txt.")
    assert not seen[0].exists()
