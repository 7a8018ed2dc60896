"""``roadvib grind`` and ``roadvib compare`` through :func:`roadvib.cli.main`."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from roadvib.cli import main
from roadvib.io import read_profile, write_profile
from roadvib.profile.generate import iso8608_profile
from roadvib.road.roughness import iri

PROFILE_1 = Path(__file__).parent.joinpath("data/real/sorel-iri-profile/profile_1.txt")


def test_grind_json_writes_a_lower_profile(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "ground.csv"
    assert main(["grind", str(PROFILE_1), "--max-depth", "3mm", "--target", "iri<=3",
                 "--format", "json", "-o", str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    before = np.loadtxt(PROFILE_1)[:, 1]
    ground = read_profile(out).elevation[0]
    cut = before - ground
    assert cut.min() >= -1e-9 and cut.max() <= 0.003 + 1e-9   # to the rounding of the file
    tr = data["tracks"][0]
    # the file holds elevations to ~0.5 µm (583.1337 m): IRI to ~1e-6 relative
    assert tr["iri_after_m_per_km"] == pytest.approx(iri(ground, 0.25), rel=1e-5)
    assert tr["iri_after_m_per_km"] < tr["iri_before_m_per_km"]
    assert data["target"] == {"kind": "iri", "value": 3.0} and data["max_depth_m"] == 0.003
    for s in tr["segments"]:
        if s["iri_m_per_km_before"] <= 3.0:
            continue
        assert s["met"] == (s["iri_m_per_km_after"] <= 3.0 + 1e-12)


def test_grind_table_csv_and_errors(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["grind", str(PROFILE_1), "--section", "500m:560m", "--head-length", "none"]) == 0
    assert "IRI before" in capsys.readouterr().out
    assert main(["grind", str(PROFILE_1), "--format", "csv", "--segment", "200m"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == "track,start_m,end_m,iri_before_m_per_km,iri_after_m_per_km,met" and len(lines) == 4
    assert main(["grind", str(PROFILE_1), "--max-depth", "-1mm"]) == 2
    assert main(["grind", str(PROFILE_1), "--target", "iri<=3", "--section", "500:560"]) == 2
    err = capsys.readouterr().err
    assert err.count("roadvib: error:") == 2 and "Traceback" not in err


def _runs(tmp_path: Path, noise: float) -> list[str]:
    road = iso8608_profile(560.0, 0.05, iso_class="B", seed=21)
    paths = []
    for k, shift in enumerate((0.0, 1.5, -2.0)):
        x = 30.0 + shift + np.arange(8001) * 0.05
        z = np.interp(x, road.distance, road.elevation[0])
        z = z + np.random.default_rng(k).normal(0, noise, z.size)
        p = road.with_elevation(z[None, :], start=0.0, name=f"run{k}")
        paths.append(str(write_profile(p, tmp_path / f"run{k}_{noise:g}.csv")))
    return paths


def test_compare_json_finds_offsets_and_passes(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    runs = _runs(tmp_path, 1e-4)
    plot = tmp_path / "cmp.png"
    assert main(["compare", *runs[1:], "--reference", runs[0], "--format", "json",
                 "--plot", str(plot), "--check"]) == 0
    data = json.loads(capsys.readouterr().out)
    t = data["tracks"][0]
    assert data["passed"] and t["repeatability"] > 0.92 and t["accuracy"] > 0.9
    offs = [r["offset_to_reference_m"] for r in t["runs"]]
    assert offs == pytest.approx([-1.5, 2.0], abs=0.01)
    assert plot.stat().st_size > 1000


def test_compare_check_fails_on_noisy_runs(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    runs = _runs(tmp_path, 3e-3)
    assert main(["compare", *runs, "--check"]) == 1
    assert "FAIL" in capsys.readouterr().out
    assert main(["compare", *runs, "--format", "csv"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == "track,a,b,correlation,offset_m" and len(lines) == 4


def test_compare_errors(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    runs = _runs(tmp_path, 1e-4)
    assert main(["compare", runs[0]]) == 2
    coarse = str(write_profile(read_profile(runs[1]).resample(0.1), tmp_path / "coarse.csv"))
    assert main(["compare", runs[0], coarse]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(e.startswith("roadvib: error:") for e in err)
    assert "reference" in err[0] and "resample" in err[1]
    assert main(["compare", runs[0], coarse, "--resample", "0.1m"]) == 0
