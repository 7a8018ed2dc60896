"""``roadvib simulate`` through ``main``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from roadvib.cli import main
from roadvib.io import read_profile, write_profile
from roadvib.profile.generate import iso8608_profile
from roadvib.response.timedomain import simulate
from roadvib.vehicle import load_vehicle


@pytest.fixture(scope="module")
def road_csv(tmp_path_factory: pytest.TempPathFactory) -> Path:
    p = iso8608_profile(300.0, 0.05, iso_class="C", seed=7)
    path = tmp_path_factory.mktemp("sim") / "road.csv"
    write_profile(p, path)
    return path


def test_json_rms_and_comfort(road_csv: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["simulate", str(road_csv), "--speed", "72km/h", "--skip", "20m", "--format", "json",
               "--seat", "driver=0.3"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert d["speed_m_s"] == pytest.approx(20.0)
    assert d["rms"]["heave_acceleration"] > 0 and d["units"]["heave_acceleration"] == "m/s²"
    assert "pitch" in d["rms"] and "histories" not in d
    # the same numbers as the library
    car = load_vehicle("barbosa2012")
    r = simulate(car, read_profile(road_csv).detrend("linear"), 20.0, outputs=["heave_acceleration", "pitch"])
    for o in ("heave_acceleration", "pitch"):
        assert d["rms"][o] == pytest.approx(r.skip(skip_m=20.0).rms_of(o), rel=1e-6)
    c = d["comfort"]
    assert c["method"] == "time" and set(c["points"]) == {"driver"} and c["class"]
    assert c["points"]["driver"]["x_m"] == 0.3


def test_histories_csv(road_csv: Path, tmp_path: Path) -> None:
    out = tmp_path / "run.csv"
    rc = main(["simulate", str(road_csv), "--speed", "20m/s", "--outputs", "heave,front_tyre_load_ratio",
               "--histories", "--format", "csv", "-o", str(out)])
    assert rc == 0
    lines = out.read_text().splitlines()
    assert lines[0] == "time_s,distance_m,heave,front_tyre_load_ratio"
    arr = np.loadtxt(out, delimiter=",", skiprows=1)
    assert arr.shape[1] == 4 and arr[1, 0] == pytest.approx(0.05 / 20.0)


def test_rms_csv_and_table(road_csv: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", str(road_csv), "--speed", "90", "--outputs", "heave", "--format", "csv"]) == 0
    assert capsys.readouterr().out.startswith("output,unit,rms\nheave,m,")
    assert main(["simulate", str(road_csv), "--speed", "90"]) == 0
    assert "ISO 2631-1" in capsys.readouterr().out


def test_bad_input(road_csv: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", str(road_csv), "--speed", "90", "--outputs", "nope"]) == 2
    assert "unknown output" in capsys.readouterr().err
    assert main(["simulate", str(road_csv), "--speed", "-5"]) == 2
    assert main(["simulate", str(road_csv), "--speed", "90", "--seat", "x=abc"]) == 2
