"""roadvib tune / roadvib plan through main(argv), and the decision plots."""

from __future__ import annotations

import json

import matplotlib
import numpy as np

from roadvib.cli import main
from roadvib.io import write_profile
from roadvib.profile.generate import paper_undulating_road
from roadvib.road.input_spectrum import RoadSpectrum
from roadvib.vehicle import load_vehicle

matplotlib.use("Agg")


def test_tune_cli_json_writes_loadable_vehicle(tmp_path, capsys):
    rc = main(["tune", "--vehicle", "quarter_barbosa2012", "--iso-class", "C", "--speeds", "60..120km/h/60",
               "--map-points", "3", "--pareto", "3", "--format", "json", "-o", str(tmp_path)])
    assert rc == 0
    data = json.loads(capsys.readouterr().out)
    assert data["optimum"]["feasible"]
    assert data["optimum"]["travel_m"] <= 0.1 * (1 + 1e-6)
    car = load_vehicle(data["vehicle_toml"])
    assert car.name == "quarter_barbosa2012-tuned"
    for name in ("design_map.png", "pareto.png", "tune.json"):
        assert (tmp_path / name).stat().st_size > 0
    # the tuned car is accepted by the other commands
    assert main(["modes", "--vehicle", data["vehicle_toml"], "--format", "json"]) == 0


def test_tune_cli_errors(capsys):
    assert main(["tune", "--speeds", "60km/h"]) == 2
    assert "iso-class" in capsys.readouterr().err
    assert main(["tune", "--iso-class", "C", "--travel-limit", "-5mm"]) == 2


def test_plan_cli(tmp_path, capsys):
    path = tmp_path / "road.csv"
    write_profile(paper_undulating_road(0, dx=0.1), path)
    rc = main(["plan", str(path), "--speed", "120km/h", "--target", "aw<=0.2", "--cost-per-m", "50",
               "--format", "json", "-o", str(tmp_path / "out")])
    assert rc == 0
    data = json.loads(capsys.readouterr().out)
    # the cost is the sum over the repairs of cost per m x length (adjacent repairs possible):
    # equal to the total length times 50 to rounding
    assert data["met"] and abs(data["cost"] - 50 * data["repaired_length_m"]) <= 1e-9 * data["cost"]
    # the target judges 50 m windows every 25 m (two 25 m segments, energy average)
    assert all(w["end_m"] - w["start_m"] == 50 for w in data["windows"][:-1])
    assert max(w["after_m_s2"] for w in data["windows"]) <= 0.2
    assert all(w["met_after"] for w in data["windows"])
    seg, w0 = data["after"]["segments"], data["windows"][0]
    assert w0["after_m_s2"] <= max(seg[0]["a_w_m_s2"][0], seg[1]["a_w_m_s2"][0]) + 1e-12
    for name in ("plan.json", "candidates.csv", "segments.csv", "repaired.csv", "plan.png"):
        assert (tmp_path / "out" / name).stat().st_size > 0
    assert main(["plan", str(path), "--section", "100..300", "--format", "csv"]) == 0
    assert capsys.readouterr().out.startswith("rank,")
    assert main(["plan", str(path), "--target", "comfort"]) == 2


def test_plots_return_axes():
    from roadvib.decisions.plan import plan
    from roadvib.decisions.repair import Repair
    from roadvib.decisions.tuning import design_map, pareto_front
    from roadvib.decisions.tuning_problem import TuningProblem
    from roadvib.plot.decisions import plot_design_map, plot_pareto, plot_repair

    p = TuningProblem(load_vehicle("quarter_barbosa2012"), RoadSpectrum.iso_class("C"), [25.0], travel_limit_m=0.08, points_per_decade=40)
    dm = design_map(p, points=4)
    ax = plot_design_map(dm, p, optimum=dm.values[dm.best_index], start=p.start)
    assert ax.get_xscale() == "log"
    assert plot_pareto(pareto_front(p, n=3)) is not None
    road = paper_undulating_road(0, dx=0.2)
    r = plan(load_vehicle("barbosa2012"), road, [120 / 3.6], target="aw<=0.25", candidates=[Repair(100.0, 300.0)])
    axs = plot_repair(r)
    assert len(axs) == 3 and np.isfinite(axs[2].get_ylim()).all()
