"""Vehicle parameters: validation, TOML round trip, CLI."""

import json

import numpy as np
import pytest

from roadvib.cli import main
from roadvib.errors import InputFileError, ParameterError
from roadvib.vehicle import (
    BUILTIN_VEHICLES,
    load_vehicle,
    read_vehicle_toml,
    vehicle_to_toml,
    write_vehicle_toml,
)


@pytest.mark.parametrize("name", sorted(BUILTIN_VEHICLES))
def test_toml_round_trip(name, tmp_path):
    v = load_vehicle(name)
    path = write_vehicle_toml(v, tmp_path / "car.toml")
    w = read_vehicle_toml(path)
    assert type(w) is type(v)
    assert w.params == v.params
    assert w.name == v.name
    for a, b in zip(v.matrices(), w.matrices(), strict=True):
        np.testing.assert_array_equal(a, b)


def test_default_car_is_table1():
    v = load_vehicle()
    p = v.params
    assert v.name == "barbosa2012"
    assert (p.body_mass_kg, p.pitch_inertia_kg_m2, p.front_unsprung_mass_kg) == (750, 360, 30)
    assert (p.cg_to_front_axle_m, p.cg_to_rear_axle_m, p.L) == (1.0, 1.4, 2.4)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"body_mass_kg": -1.0}, "parameters.body_mass_kg: Input should be greater than 0"),
        ({"front_suspension_damping_n_s_per_m": -5.0}, "front_suspension_damping_n_s_per_m"),
        ({"wheelbase_m": 2.5}, "wheelbase_m = 2.5 m but"),
        ({"colour": "red"}, "parameters.colour: unknown parameter"),
        ({"front_suspension_stiffness_n_per_m": 0.0, "rear_suspension_stiffness_n_per_m": 0.0},
         "not positive definite"),
    ],
)
def test_bad_vehicle_files_name_the_field(tmp_path, change, match):
    text = vehicle_to_toml(load_vehicle())
    path = tmp_path / "bad.toml"
    lines = [ln for ln in text.splitlines() if not any(ln.startswith(k + " ") for k in change)]
    for k, val in change.items():
        lines.append(f"{k} = {json.dumps(val)}")
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputFileError, match=match) as exc:
        read_vehicle_toml(path)
    assert "bad.toml" in str(exc.value)


def test_syntax_error_and_unknown_model(tmp_path):
    p = tmp_path / "x.toml"
    p.write_text("model = \n")
    with pytest.raises(InputFileError, match="not valid TOML"):
        read_vehicle_toml(p)
    p.write_text('model = "hovercraft"\n[parameters]\n')
    with pytest.raises(InputFileError, match="model = 'hovercraft'"):
        read_vehicle_toml(p)


def test_unknown_builtin():
    with pytest.raises(ParameterError, match="no built-in vehicle"):
        load_vehicle("batmobile")


def test_params_are_immutable():
    v = load_vehicle()
    with pytest.raises(Exception, match="frozen"):
        v.params.body_mass_kg = 1.0  # type: ignore[misc]


def test_cli_modes_json(capsys):
    assert main(["modes", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["vehicle"] == "barbosa2012"
    hz = [m["undamped_hz"] for m in data["modes"]]
    assert hz == sorted(hz)
    assert [round(h, 2) for h in hz] == [1.03, 1.88, 11.72, 11.86]
    assert set(data["modes"][0]["shape"]) == {"z1", "z2", "z3", "theta"}
    assert data["modes"][0]["shape"]["z3"]["magnitude"] == pytest.approx(1.0)


def test_cli_frf_json_and_csv(capsys, tmp_path):
    assert main(["frf", "--speed", "120km/h", "--points", "50", "--kind", "inertance", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["speed_m_s"] == pytest.approx(33.3333333)
    assert len(data["frequency_hz"]) == 50
    assert set(data["outputs"]) == {"heave", "pitch"}
    out = tmp_path / "frf.csv"
    assert main(["frf", "--speed", "25.6", "--points", "20", "--outputs", "heave,body_rear", "-o", str(out)]) == 0
    header = out.read_text().splitlines()[0]
    assert header == "frequency_hz,heave_magnitude,heave_phase_deg,body_rear_magnitude,body_rear_phase_deg"
    arr = np.loadtxt(out, delimiter=",", skiprows=1)
    assert arr.shape == (20, 5)


def test_cli_vehicle_show_toml_is_loadable(capsys, tmp_path):
    assert main(["vehicle", "show", "barbosa2012", "--format", "toml"]) == 0
    p = tmp_path / "t.toml"
    p.write_text(capsys.readouterr().out)
    assert read_vehicle_toml(p).params == load_vehicle().params
    assert main(["modes", "--vehicle", str(p)]) == 0
    capsys.readouterr()
    assert main(["vehicle", "list", "--format", "json"]) == 0
    names = [r["name"] for r in json.loads(capsys.readouterr().out)["vehicles"]]
    assert {"barbosa2012", "golden_car"} <= set(names)


def test_cli_user_errors_exit_2_without_traceback(capsys, tmp_path):
    assert main(["frf", "--speed", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("roadvib: error: --speed") and "Traceback" not in err
    bad = tmp_path / "bad.toml"
    bad.write_text('model = "half_car"\n[parameters]\nbody_mass_kg = 1\n')
    assert main(["modes", "--vehicle", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "bad.toml" in err and "Field required" in err
    assert main(["frf", "--speed", "10 furlongs"]) == 2
    assert "unknown speed unit" in capsys.readouterr().err


def test_full_car_shares_the_wheelbase_check_and_keeps_its_field_order():
    from roadvib.vehicle import FullCarParams

    p = load_vehicle("fullcar_sedan").params
    data = p.model_dump()
    assert p.L == p.cg_to_front_axle_m + p.cg_to_rear_axle_m
    with pytest.raises(ValueError, match=f"wheelbase_m = 9.0 m but .* = {p.L} m"):
        FullCarParams(**{**data, "wheelbase_m": 9.0})
    # the TOML layout lists each model's own fields in its own order (not base fields first)
    keys = list(data)
    assert keys[:6] == ["body_mass_kg", "pitch_inertia_kg_m2", "roll_inertia_kg_m2", "cg_to_front_axle_m",
                        "cg_to_rear_axle_m", "wheelbase_m"]
    assert keys[-2:] == ["front_anti_roll_bar_n_m_per_rad", "rear_anti_roll_bar_n_m_per_rad"]


def test_registry_is_complete_whatever_was_imported():
    """The model types and built-ins are one table in roadvib.vehicle.library, not filled by
    importing model modules: a fresh interpreter that imports only the library sees them all
    and reads a full car, truck and seated TOML layout."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from roadvib.vehicle.library import BUILTIN_VEHICLES, MODEL_TYPES, vehicle_from_dict, vehicle_to_dict\n"
        "print(sorted(MODEL_TYPES))\n"
        "print(sorted(BUILTIN_VEHICLES))\n"
        "for n in ('fullcar_sedan', 'truck_3axle_walking_beam', 'truck_2axle_seat'):\n"
        "    v = BUILTIN_VEHICLES[n]()\n"
        "    assert type(vehicle_from_dict(vehicle_to_dict(v))) is type(v), n\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         timeout=120).stdout.splitlines()
    assert out[0] == str(["full_car", "half_car", "quarter_car", "seated", "truck_2axle", "truck_3axle",
                          "truck_3axle_walking_beam"])
    assert out[1] == str(sorted([
        "barbosa2012", "barbosa2012_seat", "fullcar_barbosa2012", "fullcar_sedan", "fullcar_sedan_seat",
        "golden_car", "quarter_barbosa2012", "truck_2axle", "truck_2axle_seat", "truck_3axle",
        "truck_3axle_walking_beam"]))
