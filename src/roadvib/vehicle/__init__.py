"""Vehicle models: one linear core (:class:`VehicleModel`) and its instances.

- :class:`QuarterCar` (2 DOF), the ASTM golden car (``golden_car``)
- :class:`HalfCar` (4 DOF, the paper's model; ``barbosa2012`` is the default car)

Load one with :func:`load_vehicle` (built-in name or TOML file).
"""

from __future__ import annotations

from types import ModuleType
from typing import TYPE_CHECKING, Any

DEFAULT_VEHICLE = "barbosa2012"
"""Name of the default built-in vehicle (the paper's half car)."""

# The submodules are loaded on first use of one of their names (PEP 562): `import
# roadvib.vehicle` (the CLI's help screens, which need only DEFAULT_VEHICLE) then imports
# neither numpy (base) nor pydantic (the parameter classes and the library).
_LAZY = {
    "Mode": "base", "OutputSpec": "base", "SystemMatrices": "base", "VehicleModel": "base",
    "require_vehicle": "base",
    "FullCar": "full", "FullCarParams": "full", "HalfCar": "half", "HalfCarParams": "half",
    "BUILTIN_VEHICLES": "library", "MODEL_TYPES": "library", "builtin_vehicle": "library",
    "load_vehicle": "library", "read_vehicle_toml": "library",
    "vehicle_to_toml": "library", "write_vehicle_toml": "library",
    "QuarterCar": "quarter", "QuarterCarParams": "quarter", "SeatParams": "seat",
    "SeatedVehicle": "seat", "ThreeAxleTruck": "truck", "TwoAxleTruck": "truck",
    "WalkingBeamTruck": "truck",
}

if TYPE_CHECKING:
    from roadvib.vehicle.base import Mode, OutputSpec, SystemMatrices, VehicleModel, require_vehicle
    from roadvib.vehicle.full import FullCar, FullCarParams
    from roadvib.vehicle.half import HalfCar, HalfCarParams
    from roadvib.vehicle.library import (
        BUILTIN_VEHICLES,
        MODEL_TYPES,
        builtin_vehicle,
        load_vehicle,
        read_vehicle_toml,
        vehicle_to_toml,
        write_vehicle_toml,
    )
    from roadvib.vehicle.quarter import QuarterCar, QuarterCarParams
    from roadvib.vehicle.seat import SeatedVehicle, SeatParams
    from roadvib.vehicle.truck import ThreeAxleTruck, TwoAxleTruck, WalkingBeamTruck


def _module(short: str) -> ModuleType:
    """The submodule ``short`` of this package, by a plain import statement (the import
    graph and type checkers see every one)."""
    if short == "base":
        from roadvib.vehicle import base

        return base
    if short == "full":
        from roadvib.vehicle import full

        return full
    if short == "half":
        from roadvib.vehicle import half

        return half
    if short == "library":
        from roadvib.vehicle import library

        return library
    if short == "quarter":
        from roadvib.vehicle import quarter

        return quarter
    if short == "seat":
        from roadvib.vehicle import seat

        return seat
    from roadvib.vehicle import truck

    return truck


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'roadvib.vehicle' has no attribute {name!r}")
    value = getattr(_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)


__all__ = [
    "BUILTIN_VEHICLES",
    "DEFAULT_VEHICLE",
    "MODEL_TYPES",
    "FullCar",
    "FullCarParams",
    "HalfCar",
    "HalfCarParams",
    "Mode",
    "OutputSpec",
    "QuarterCar",
    "QuarterCarParams",
    "SeatParams",
    "SeatedVehicle",
    "SystemMatrices",
    "ThreeAxleTruck",
    "TwoAxleTruck",
    "VehicleModel",
    "WalkingBeamTruck",
    "builtin_vehicle",
    "load_vehicle",
    "read_vehicle_toml",
    "require_vehicle",
    "vehicle_to_toml",
    "write_vehicle_toml",
]
