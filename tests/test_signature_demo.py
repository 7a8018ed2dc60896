"""The paper road's 34 m undulation is found on the demo road by psd, analyze and the report."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from roadvib.cli import main
from roadvib.io import write_profile
from roadvib.profile.generate import iso8608_profile, paper_undulating_road
from roadvib.road import spectrum


@pytest.fixture(scope="module")
def demo_road():
    return paper_undulating_road(seed=2012)  # the road `roadvib demo` builds


def test_signature_finds_34m_on_the_demo_road(demo_road) -> None:
    found = spectrum.signature(demo_road)
    assert found and found[0].wavelength_m == pytest.approx(34.0, rel=0.06)


@pytest.mark.parametrize("seed", range(4))
def test_signature_quiet_on_plain_roads(seed: int) -> None:
    assert spectrum.signature(iso8608_profile(500.0, 0.05, iso_class="A", seed=seed)) == []


def test_psd_cli_lists_the_34m_peak(demo_road, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "paper.csv"
    write_profile(demo_road, f)
    assert main(["psd", str(f), "--format", "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    waves = [p["wavelength_m"] for p in d["tracks"][0]["peaks"]]
    assert waves and waves[0] == pytest.approx(34.0, rel=0.06)


def test_analyze_and_report_show_the_34m_peak(demo_road, tmp_path: Path) -> None:
    from roadvib.analysis import analyze

    res = analyze(demo_road, speed_m_s=120 / 3.6)
    assert res.peaks["left"][0].wavelength_m == pytest.approx(34.0, rel=0.06)
    res.report(tmp_path / "rep")
    html = (tmp_path / "rep" / "report.html").read_text()
    assert f"{res.peaks['left'][0].wavelength_m:.2f}" in html
