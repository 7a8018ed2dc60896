"""Streaming reads (roadvib.io.stream): pieces concatenated equal the whole read bit for
bit, the whole read's checks and messages, errors naming file and line.

The reference for the values is :func:`roadvib.io.read_profile` (the whole read) and, for
the generated files, the numbers the test wrote (an independent numpy parse of the text).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from pathlib import Path

import numpy as np
import pytest

from roadvib.errors import InputFileError, ParameterError
from roadvib.io import ProfileReader, iter_profile_chunks, read_profile, write_profile
from roadvib.profile import Profile

REAL = Path(__file__).parent.joinpath("data/real")
needs_real = pytest.mark.skipif(not (REAL / "sorel-iri-profile").exists(),
                                reason="shared real data not present")


def _assert_same(whole: Profile, path: Path, *, block_bytes: int = 1 << 12,
                 chunk: int = 997, overlap: int = 61, **options: object) -> None:
    """Pieces (several block and chunk sizes) == the whole read, bit for bit."""
    for bb in (1024, block_bytes, 1 << 22):
        r = ProfileReader(path, block_bytes=bb, **options)
        assert (r.n_samples, r.dx, r.start) == (whole.n_samples, whole.dx, whole.start)
        assert tuple(r.track_names) == whole.track_names
        pieces = list(r.chunks(chunk, overlap_samples=overlap))
        core = np.concatenate([c.core_elevation for c in pieces], axis=1)
        assert core.tobytes() == whole.elevation.tobytes()  # NaN included, bit for bit
        for c in pieces:
            i = c.offset
            assert c.profile.start == whole.start + i * whole.dx
            assert c.profile.dx == whole.dx
            seg = whole.elevation[:, i : i + c.profile.n_samples]
            assert c.profile.elevation.tobytes() == seg.tobytes()
        assert pieces[0].core.start == 0 and pieces[-1].offset + pieces[-1].core.stop == whole.n_samples
        back = ProfileReader(path, block_bytes=bb, **options).read()
        assert back.elevation.tobytes() == whole.elevation.tobytes()
        meta = {k: v for k, v in whole.metadata.items() if k != "missing_samples"}
        assert {k: v for k, v in back.metadata.items() if k != "missing_samples"} == meta


def _road(iso_road: Callable[..., np.ndarray], n: int, tracks: int = 2, seed: int = 3
          ) -> np.ndarray:
    return np.vstack([iso_road("B", (n - 1) * 0.025, 0.025, seed + k) for k in range(tracks)])


@needs_real
@pytest.mark.parametrize("name", ["profile_1.txt"])
def test_real_whitespace_file(name: str) -> None:
    f = REAL / "sorel-iri-profile" / name
    whole = read_profile(f)
    _assert_same(whole, f, chunk=300, overlap=25)
    raw = np.loadtxt(f)  # independent parse
    assert np.array_equal(whole.elevation[0], raw[:, 1])


@needs_real
def test_real_irregular_file_is_refused_with_its_line() -> None:
    f = REAL / "sorel-iri-profile" / "profile_2.txt"
    with pytest.raises(InputFileError, match=r"profile_2\.txt.*line \d+.*irregular spacing"):
        list(iter_profile_chunks(f, 500))
    with pytest.raises(ParameterError, match="resample_dx"):
        ProfileReader(f, resample_dx=0.25)


@pytest.mark.parametrize("big", [False, True])
def test_csv_header_units_comments_and_crlf(tmp_path: Path, iso_road, big: bool) -> None:
    n = 30_001 if big else 1_201  # big: pyarrow per block; small: the line parser
    z = _road(iso_road, n) * 1e3  # mm
    x = 1234.5 + 0.025 * np.arange(n)
    lines = ["# survey of route 7", "distance_m,left_mm,right_mm"]
    lines += [f"{a:.3f},{float(b)!r},{float(c)!r}" for a, b, c in zip(x, z[0], z[1], strict=True)]
    lines.insert(500, "# operator note in the middle")
    lines.insert(900, "")
    f = tmp_path / "units.csv"
    f.write_bytes(("\r\n".join(lines) + "\r\n").encode())
    whole = read_profile(f)
    assert np.array_equal(whole.elevation, z * 1e-3)  # independent: the numbers written
    _assert_same(whole, f)


def test_decimal_comma_semicolon(tmp_path: Path, iso_road) -> None:
    n = 20_001
    z = _road(iso_road, n)
    rows = [f"{0.025 * i:.3f};{a:.9f};{b:.9f}".replace(".", ",")
            for i, (a, b) in enumerate(zip(z[0], z[1], strict=True))]
    f = tmp_path / "komma.csv"
    f.write_text("Station [m];links [m];rechts [m]\n" + "\n".join(rows) + "\n")
    whole = read_profile(f, decimal=",")
    assert np.allclose(whole.elevation, z, atol=1e-9)
    _assert_same(whole, f, decimal=",")


def test_whitespace_decimal_comma_and_given_dx(tmp_path: Path, iso_road) -> None:
    z = _road(iso_road, 8_001, tracks=1)[0]
    f = tmp_path / "one.txt"
    f.write_text("\n".join(f"{v:.8f}".replace(".", ",") for v in z) + "\n")
    whole = read_profile(f, decimal=",", dx=0.025, start=100.0)
    assert whole.dx == 0.025 and whole.start == 100.0
    _assert_same(whole, f, decimal=",", dx=0.025, start=100.0)


def test_gaps_kept_and_refused(tmp_path: Path, iso_road) -> None:
    n = 40_001
    z = _road(iso_road, n)
    z[0, 5000:5004] = np.nan
    z[1, 12_000:12_900] = np.nan  # across several blocks
    z[0, -3:] = np.nan            # at the end
    cells = [[f"{0.025 * i:.3f}", "" if np.isnan(a) else f"{a:.6f}",
              "-9999" if np.isnan(b) else f"{b:.6f}"] for i, (a, b) in enumerate(z.T)]
    f = tmp_path / "gaps.csv"
    f.write_text("distance,left,right\n" + "\n".join(",".join(c) for c in cells) + "\n")
    whole = read_profile(f, on_gaps="keep")
    assert int(np.isnan(whole.elevation).sum()) == 907
    _assert_same(whole, f, on_gaps="keep")
    r = ProfileReader(f, on_gaps="keep")
    r.read()
    assert r.metadata["missing_samples"] == whole.metadata["missing_samples"] == 907
    with pytest.raises(InputFileError) as ref:
        read_profile(f)
    with pytest.raises(InputFileError) as got:
        list(iter_profile_chunks(f, 4000))
    assert str(got.value) == str(ref.value)
    assert "3 gap(s)" in str(ref.value)


@pytest.mark.parametrize("binary", [False, True])
def test_erd_text_and_binary(tmp_path: Path, iso_road, binary: bool) -> None:
    z = _road(iso_road, 50_001, tracks=3)
    prof = Profile.from_arrays(z, 0.025, start=250.0, track_names=["l", "r", "c"], name="e")
    f = write_profile(prof, tmp_path / "e.erd", binary=binary)
    whole = read_profile(f)
    if binary:  # independent: the float32 mm values written
        ref = np.fromfile(f.with_name(f.name + ".bin"), "<f4").reshape(-1, 3).T
        assert np.array_equal(whole.elevation, ref.astype(float) * 1e-3)
    _assert_same(whole, f, block_bytes=1 << 15, chunk=4096, overlap=300)


def test_erd_text_layout_free_and_truncated(tmp_path: Path) -> None:
    head = "ERDFILEV2.00\n2,6,-1,1,4,0.25,-1,\nUNITSNAM mm mm\nXUNITS  m\nEND\n"
    vals = np.arange(12) * 0.125
    f = tmp_path / "free.erd"
    # values in order, line breaks not significant (as the whole read takes them)
    f.write_text(head + " ".join(f"{v}" for v in vals[:5]) + "\n" + " ".join(f"{v}" for v in vals[5:]) + "\n")
    whole = read_profile(f, check_plausibility=False)
    _assert_same(whole, f, chunk=2, overlap=1, check_plausibility=False)
    g = tmp_path / "short.erd"
    g.write_text(head + "\n".join(f"{a} {b}" for a, b in vals[:10].reshape(5, 2)) + "\n")
    with pytest.raises(InputFileError) as ref:
        read_profile(g, check_plausibility=False)
    with pytest.raises(InputFileError) as got:
        list(iter_profile_chunks(g, 2, check_plausibility=False))
    assert str(got.value) == str(ref.value)
    assert "5 samples where the header says 6" in str(got.value)


def test_windows_are_the_batch_windows(tmp_path: Path, iso_road) -> None:
    from roadvib.batch.compute import window

    z = _road(iso_road, 12_345)
    f = write_profile(Profile.from_arrays(z, 0.025, start=17.0), tmp_path / "w.csv")
    whole = read_profile(f)
    bounds = [(whole.start + a - 30.0, whole.start + a + 100.0 + 30.0) for a in range(0, 300, 100)]
    got = list(ProfileReader(f).windows(bounds))
    for (a, b), p in zip(bounds, got, strict=True):
        ref = window(whole, a, b)
        assert (p.start, p.dx, p.n_samples) == (ref.start, ref.dx, ref.n_samples)
        assert p.elevation.tobytes() == ref.elevation.tobytes()


def _bad_csv(tmp_path: Path, iso_road, edit: Callable[[list[str]], None], n: int = 30_001) -> Path:
    z = _road(iso_road, n)
    lines = ["distance,left,right"] + [f"{0.025 * i:.3f},{a:.6f},{b:.6f}"
                                       for i, (a, b) in enumerate(z.T)]
    edit(lines)
    f = tmp_path / "bad.csv"
    f.write_text("\n".join(lines) + "\n")
    return f


@pytest.mark.parametrize(("edit", "line", "match"), [
    (lambda ls: ls.__setitem__(20_000, "499.975,0.1,abc"), 20_001, "not a number: 'abc'"),
    (lambda ls: ls.__setitem__(15_000, "0.5,0.1"), 15_001, "2 column"),
    (lambda ls: ls.__setitem__(25_000, "10,0.0,0.0"), 25_001, "distance goes backwards"),
    (lambda ls: ls.__setitem__(7_000, ",0.0,0.0"), 7_001, "distance is missing"),
])
def test_line_errors_name_file_and_line(tmp_path: Path, iso_road, edit, line: int,
                                        match: str) -> None:
    f = _bad_csv(tmp_path, iso_road, edit)
    with pytest.raises(InputFileError, match=match) as ref:
        read_profile(f)
    with pytest.raises(InputFileError, match=match) as got:
        list(iter_profile_chunks(f, 2000, block_bytes=1 << 14))
    assert f"line {line}" in str(got.value) and "bad.csv" in str(got.value)
    assert str(got.value) == str(ref.value)


@pytest.mark.parametrize("problem", ["spike", "mm_as_m", "rough_stretch"])
def test_whole_file_checks_same_message_before_the_last_piece(tmp_path: Path, iso_road,
                                                              problem: str) -> None:
    def edit(ls: list[str]) -> None:
        if problem == "spike":
            ls[28_000] = "699.975,0.9,0.0"
        elif problem == "mm_as_m":
            for i in range(1, len(ls)):
                d, a, b = ls[i].split(",")
                ls[i] = f"{d},{float(a) * 1e3:.3f},{float(b) * 1e3:.3f}"
        else:  # 100 m of rubbish in the middle (inside the guard's window)
            for i in range(14_000, 18_000):
                d, _, b = ls[i].split(",")
                ls[i] = f"{d},{0.03 * np.sin(2 * np.pi * float(d) / 2.0):.6f},{b}"

    f = _bad_csv(tmp_path, iso_road, edit)
    with pytest.raises(InputFileError) as ref:
        read_profile(f)
    got_pieces = []
    with pytest.raises(InputFileError) as got:
        for c in iter_profile_chunks(f, 1000, block_bytes=1 << 14):
            got_pieces.append(c.offset + c.core.stop)
    assert str(got.value) == str(ref.value)
    assert not got_pieces or got_pieces[-1] < 30_001  # the last piece never came
    # and accepted when the guards are off (or the unit given), with the whole read's values
    opts = {"elevation_unit": "mm"} if problem == "mm_as_m" else {"check_plausibility": False}
    whole = read_profile(f, **opts)
    _assert_same(whole, f, **opts)


def test_refuses_what_it_does_not_stream(tmp_path: Path) -> None:
    f = tmp_path / "mac.csv"
    f.write_bytes(b"distance,z\r0,0\r0.25,0.001\r0.5,0.002\r")
    with pytest.raises(InputFileError, match="lone carriage returns"):
        ProfileReader(f)
    with pytest.raises(ParameterError, match="fill_gaps"):
        ProfileReader(f, fill_gaps=1.0)
    crg = next(REAL.glob("*/*.crg"), None)
    if crg is not None:
        with pytest.raises(ParameterError, match="format"):
            ProfileReader(crg)
    g = tmp_path / "ok.csv"
    g.write_text("distance,z\n0,0\n0.25,0.001\n0.5,0.002\n")
    with pytest.raises(ParameterError, match="chunk_samples"):
        list(ProfileReader(g).chunks())
    with pytest.raises(ParameterError, match="increasing chainage"):
        list(ProfileReader(g, check_plausibility=False).windows([(0.25, 0.5), (0.0, 0.25)]))


def test_chunk_length_in_metres_and_overlap(tmp_path: Path, iso_road) -> None:
    z = _road(iso_road, 4_001, tracks=1)
    f = write_profile(Profile.from_arrays(z, 0.025), tmp_path / "m.csv")
    pieces = list(iter_profile_chunks(f, chunk_length_m=25.0, overlap_m=1.0))
    assert [c.core.stop - c.core.start for c in pieces] == [1000, 1000, 1000, 1001]
    assert [c.offset for c in pieces] == [0, 960, 1960, 2960]
    assert pieces[1].profile.start == pytest.approx(24.0)


def test_random_files_read_as_whole_or_fail_alike(tmp_path: Path) -> None:
    """Random small and medium files with bad cells, missing values, comments, blank
    lines, CRLF, decimal commas, cut rows: the streamed read gives the whole read's values
    or its very error message (the first problem the whole read names)."""
    import random
    import warnings

    from roadvib.errors import RoadvibError

    rng = random.Random(1)
    for t in range(120):
        n = rng.choice([3, 10, 50, 400, 5000])
        delim = rng.choice([",", ";", "\t", " "])
        dec = "," if (delim in ";\t " and rng.random() < 0.3) else "."
        eol = rng.choice(["\n", "\r\n"])
        unit = rng.choice(["m", "mm"])
        z = np.cumsum(np.random.default_rng(t).normal(0, 1e-3, (2, n)), axis=1)
        z *= 1e3 if unit == "mm" else 1.0
        lines = [delim.join(["distance_m", f"left_{unit}", f"right_{unit}"])] if t % 3 else []
        for i in range(n):
            cells = [f"{0.25 * i:.2f}", repr(float(z[0, i])), f"{z[1, i]:.7f}"]
            r = rng.random()
            if r < 0.01:
                cells[1] = rng.choice(["", "nan", "NA", "-9999", "null", "x", "inf", "1,5"])
            elif r < 0.012:
                cells[0] = rng.choice(["0", "1e9", "nan", "-9999"])
            elif r < 0.015:
                cells = cells[:2]
            s = delim.join(cells)
            lines.append(s.replace(".", ",") if dec == "," else s)
            r = rng.random()
            if r < 0.01:
                lines.append("# note")
            elif r < 0.02:
                lines.append(rng.choice(["", "   "]))
        f = tmp_path / f"f{t}.csv"
        f.write_bytes((eol.join(lines) + (eol if rng.random() < 0.9 else "")).encode())
        opts = {"decimal": dec, "on_gaps": rng.choice(["keep", "error"]),
                "check_plausibility": rng.random() < 0.5}
        results = []
        bb = rng.choice([1024, 4096])
        for read in (partial(read_profile, f, **opts),
                     lambda f=f, opts=opts, bb=bb: ProfileReader(f, block_bytes=bb, **opts).read()):
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    p = read()
                results.append((p.elevation.tobytes(), p.dx, p.start))
            except RoadvibError as exc:
                results.append(str(exc))
        assert results[0] == results[1], (f, opts)


def test_batch_chunks_from_the_stream(tmp_path: Path, iso_road) -> None:
    """What batch would consume: the segment grid from the reader's grid and the chunk
    windows of roadvib.batch.compute, equal to those cut from the whole read."""
    from roadvib.batch import compute
    from roadvib.batch.config import BatchConfig

    z = _road(iso_road, 100_001)  # 2.5 km
    f = write_profile(Profile.from_arrays(z, 0.025, start=3.0), tmp_path / "b.erd", binary=True)
    config = BatchConfig()
    whole = read_profile(f)
    reader = ProfileReader(f)
    start, end = compute.segment_grid(whole, config.segment_length_m)
    s2, e2 = compute.segment_grid(reader, config.segment_length_m)  # type: ignore[arg-type]
    assert start.tobytes() == s2.tobytes() and end.tobytes() == e2.tobytes()
    ref = list(compute._chunks(whole, config, start, end))
    per = round(config.chunk_length_m / config.segment_length_m)
    overlap = 3.0 * config.bands.long_wave_m[1]
    bounds = [(max(reader.start, start[i] - overlap),
               min(reader.end, end[min(start.size, i + per) - 1] + overlap))
              for i in range(0, start.size, per)]
    got = list(reader.windows(bounds))
    assert len(got) == len(ref) > 1
    for (_, w), p in zip(ref, got, strict=True):
        assert (p.start, p.dx, p.n_samples) == (w.start, w.dx, w.n_samples)
        assert p.elevation.tobytes() == w.elevation.tobytes()
