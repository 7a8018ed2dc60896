"""Built-in vehicles by name, the model-type registry and the vehicle TOML format.

Vehicle TOML (``roadvib vehicle show NAME --format toml`` prints a template)::

    model = "half_car"            # a key of MODEL_TYPES
    name = "my-car"
    description = "free text"

    [parameters]                  # the fields of the model's parameter class, SI units
    body_mass_kg = 750.0          # units are in the names: _kg, _m, _n_per_m, _n_s_per_m …
    ...

Unknown keys are refused; every value is checked (masses and inertias > 0, stiffness
and damping >= 0, wheelbase = b + c).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pydantic
import tomli_w

from roadvib.errors import InputFileError, ParameterError, format_validation_error
from roadvib.io.toml_file import read_toml
from roadvib.vehicle import DEFAULT_VEHICLE, examples
from roadvib.vehicle.base import VehicleModel
from roadvib.vehicle.full import FullCar
from roadvib.vehicle.half import HalfCar, HalfCarParams
from roadvib.vehicle.quarter import QuarterCar, QuarterCarParams
from roadvib.vehicle.seat import SeatedVehicle
from roadvib.vehicle.truck import ThreeAxleTruck, TwoAxleTruck, WalkingBeamTruck

__all__ = [
    "BUILTIN_VEHICLES",
    "MODEL_TYPES",
    "builtin_vehicle",
    "load_vehicle",
    "read_vehicle_toml",
    "vehicle_from_dict",
    "vehicle_to_dict",
    "vehicle_to_toml",
    "write_vehicle_toml",
]


def _barbosa2012() -> VehicleModel:
    return HalfCar(
        HalfCarParams(
            body_mass_kg=750.0,
            pitch_inertia_kg_m2=360.0,
            cg_to_front_axle_m=1.0,
            cg_to_rear_axle_m=1.4,
            front_unsprung_mass_kg=30.0,
            rear_unsprung_mass_kg=30.0,
            front_suspension_stiffness_n_per_m=18250.0,
            rear_suspension_stiffness_n_per_m=18250.0,
            front_suspension_damping_n_s_per_m=912.5,
            rear_suspension_damping_n_s_per_m=912.5,
            front_tyre_stiffness_n_per_m=150000.0,
            rear_tyre_stiffness_n_per_m=150000.0,
            front_tyre_damping_n_s_per_m=0.0,
            rear_tyre_damping_n_s_per_m=0.0,
        ),
        name="barbosa2012",
        description=(
            "Barbosa (2012) Table 1 half car (medium passenger car), b = 1.0 m, c = 1.4 m "
            "(reproduces Table 3)"
        ),
    )


def _golden_car() -> VehicleModel:
    # ASTM E1926 / Sayers (1986) WTP-46: per unit sprung mass, k1 = 653, k2 = 63.3, c = 6.0, mu = 0.15
    return QuarterCar(
        QuarterCarParams(
            sprung_mass_kg=1.0,
            unsprung_mass_kg=0.15,
            suspension_stiffness_n_per_m=63.3,
            suspension_damping_n_s_per_m=6.0,
            tyre_stiffness_n_per_m=653.0,
            tyre_damping_n_s_per_m=0.0,
        ),
        name="golden_car",
        description="ASTM E1926 golden quarter car (IRI reference), per unit sprung mass",
    )


def _quarter_barbosa() -> VehicleModel:
    return QuarterCar(
        QuarterCarParams(
            sprung_mass_kg=375.0,
            unsprung_mass_kg=30.0,
            suspension_stiffness_n_per_m=18250.0,
            suspension_damping_n_s_per_m=912.5,
            tyre_stiffness_n_per_m=150000.0,
            tyre_damping_n_s_per_m=0.0,
        ),
        name="quarter_barbosa2012",
        description="Quarter of the barbosa2012 car: half the body on one Table 1 wheel",
    )


MODEL_TYPES: dict[str, type[VehicleModel]] = {
    cls.model_type: cls
    for cls in (QuarterCar, HalfCar, FullCar, TwoAxleTruck, ThreeAxleTruck, WalkingBeamTruck, SeatedVehicle)
}
"""Model type name (the TOML ``model`` key) → class: every model type (a new one is added here)."""

BUILTIN_VEHICLES: dict[str, Callable[[], VehicleModel]] = {
    "barbosa2012": _barbosa2012,
    "golden_car": _golden_car,
    "quarter_barbosa2012": _quarter_barbosa,
    "fullcar_barbosa2012": examples.fullcar_barbosa2012,
    "fullcar_sedan": examples.fullcar_sedan,
    "truck_2axle": examples.truck_2axle,
    "truck_3axle": examples.truck_3axle,
    "truck_3axle_walking_beam": examples.truck_3axle_walking_beam,
    "barbosa2012_seat": examples.barbosa2012_seat,
    "fullcar_sedan_seat": examples.fullcar_sedan_seat,
    "truck_2axle_seat": examples.truck_2axle_seat,
}
"""Built-in vehicle name → factory: every built-in (the quarter and half cars above, the
full cars, trucks and seats of :mod:`roadvib.vehicle.examples`)."""


def builtin_vehicle(name: str) -> VehicleModel:
    """A built-in vehicle by name (see :data:`BUILTIN_VEHICLES`)."""
    try:
        return BUILTIN_VEHICLES[name]()
    except KeyError:
        raise ParameterError(
            "vehicle", f"no built-in vehicle {name!r}; choose from {', '.join(sorted(BUILTIN_VEHICLES))} or give a TOML file"
        ) from None


def vehicle_from_dict(data: dict[str, Any], *, source: str | Path | None = None) -> VehicleModel:
    """Build a vehicle from the TOML layout (``model``, ``name``, ``description``, ``parameters``)."""
    allowed = {"model", "name", "description", "parameters"}
    extra = set(data) - allowed
    if extra:
        raise InputFileError(source, f"unknown key {sorted(extra)[0]!r} (allowed: {', '.join(sorted(allowed))})")
    model = data.get("model")
    if model not in MODEL_TYPES:
        raise InputFileError(source, f"model = {model!r}: choose from {', '.join(sorted(MODEL_TYPES))}")
    params = data.get("parameters")
    if not isinstance(params, dict):
        raise InputFileError(source, "missing [parameters] table")
    cls = MODEL_TYPES[model]
    try:
        p = cls.params_type(**params)  # type: ignore[attr-defined]
    except pydantic.ValidationError as exc:
        msg = format_validation_error(exc, prefix="parameters.", unknown="unknown parameter", show_input=True)
        raise InputFileError(source, msg) from None
    try:
        return cls(p, name=str(data.get("name", model)), description=str(data.get("description", "")))
    except ParameterError as exc:
        raise InputFileError(source, str(exc)) from None


def vehicle_to_dict(vehicle: VehicleModel) -> dict[str, Any]:
    """The TOML layout of a vehicle (optional fields left at None are omitted)."""
    params = {k: v for k, v in vehicle.params.model_dump().items() if v is not None}
    return {
        "model": vehicle.model_type,
        "name": vehicle.name,
        "description": vehicle.description,
        "parameters": params,
    }


def vehicle_to_toml(vehicle: VehicleModel) -> str:
    """TOML text of a vehicle, with a comment line per parameter giving its meaning."""
    d = vehicle_to_dict(vehicle)
    head = {k: d[k] for k in ("model", "name", "description")}
    lines = ["# roadvib vehicle file: SI units, named in each key", tomli_w.dumps(head).rstrip(), "", "[parameters]"]
    fields = type(vehicle.params).model_fields
    for key, value in d["parameters"].items():
        desc = fields[key].description or ""
        lines.append(f"{tomli_w.dumps({key: value}).strip():<48} # {desc}")
    return "\n".join(lines) + "\n"


def read_vehicle_toml(path: str | Path) -> VehicleModel:
    """Read a vehicle TOML file."""
    path = Path(path)
    return vehicle_from_dict(read_toml(path), source=path)


def write_vehicle_toml(vehicle: VehicleModel, path: str | Path) -> Path:
    """Write a vehicle TOML file atomically."""
    from roadvib.io.atomic import write_text_atomic

    return write_text_atomic(path, vehicle_to_toml(vehicle))


def load_vehicle(spec: str | Path | VehicleModel | None = None) -> VehicleModel:
    """A vehicle from a built-in name, a TOML path, or a model (returned as is).

    ``None`` gives the default car, ``barbosa2012``.
    """
    if isinstance(spec, VehicleModel):
        return spec
    if spec is None:
        return builtin_vehicle(DEFAULT_VEHICLE)
    s = str(spec)
    if s in BUILTIN_VEHICLES:
        return builtin_vehicle(s)
    if s.endswith(".toml") or Path(s).exists():
        return read_vehicle_toml(s)
    return builtin_vehicle(s)
