"""``roadvib iri`` and ``roadvib psd`` through :func:`roadvib.cli.main`."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from roadvib.cli import main
from roadvib.road import roughness

PROFILE_1 = Path(__file__).parent.joinpath("data/real/sorel-iri-profile/profile_1.txt")


def test_iri_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["iri", str(PROFILE_1), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    tr = data["tracks"][0]
    y = np.loadtxt(PROFILE_1)[:, 1]
    assert tr["overall_m_per_km"] == pytest.approx(roughness.iri(y, 0.25), rel=1e-12)
    assert data["mri_m_per_km"] == pytest.approx(tr["overall_m_per_km"])
    segs = tr["segments"]
    assert [s["start_m"] for s in segs] == [478, 578, 678, 778, 878, 978]
    assert segs[-1]["end_m"] == 1022 and segs[-1]["partial"] and not segs[0]["partial"]
    assert segs[1]["condition"] == "fair" and segs[0]["condition"] == "poor"


def test_iri_csv_segment_in_miles(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["iri", str(PROFILE_1), "--format", "csv", "--segment", "0.1mi"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith("track,start_m,end_m,iri_m_per_km")
    assert len(lines) == 1 + 4
    assert float(lines[2].split(",")[1]) == pytest.approx(478 + 160.9344, abs=1e-3)


def test_iri_table_and_bad_input(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["iri", str(PROFILE_1), "--classes", "3:ok,inf:bad"]) == 0
    out = capsys.readouterr().out
    assert "overall" in out and "ok" in out
    assert main(["iri", str(PROFILE_1), "--segment", "-5m"]) == 2
    assert "--segment" in capsys.readouterr().err
    assert main(["iri", str(PROFILE_1), "--half-car"]) == 2
    assert main(["iri", str(tmp_path / "missing.csv")]) == 2


def test_psd_json_and_plot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    png = tmp_path / "psd.png"
    assert main(["psd", str(PROFILE_1), "--format", "json", "--plot", str(png)]) == 0
    data = json.loads(capsys.readouterr().out)
    tr = data["tracks"][0]
    assert set(tr) >= {"name", "n_cycles_per_m", "gd_m3", "iso8608", "peaks"}
    assert set(tr["iso8608"]) >= {"class", "gd_n0_m3", "gd_n0_free_m3", "waviness"}
    assert tr["iso8608"]["class"] == "B"
    assert len(tr["n_cycles_per_m"]) == len(tr["gd_m3"]) > 100
    assert data["notes"] and "Nyquist" in data["notes"][0]
    assert png.stat().st_size > 1000


def test_psd_csv(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["psd", str(PROFILE_1), "--format", "csv"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == "n_cycles_per_m,wavelength_m,gd_left_m3"
    n, lam, g = (float(v) for v in lines[1].split(","))
    assert lam == pytest.approx(1 / n, rel=1e-6) and g > 0
