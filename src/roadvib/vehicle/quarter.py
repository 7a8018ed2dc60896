"""Quarter car (2 DOF) and the ASTM E1926 golden car."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import BaseModel, Field

from roadvib.vehicle.base import G_ACCEL, OutputSpec, SystemMatrices, VehicleModel
from roadvib.vehicle.params import VehicleParams

__all__ = ["QuarterCar", "QuarterCarParams"]


class QuarterCarParams(VehicleParams):
    """Quarter-car parameters (SI). Coordinates ``[zs, zu]``: sprung (body) and unsprung
    (wheel) displacement, m, up positive."""

    sprung_mass_kg: float = Field(gt=0, description="body mass carried by this wheel, kg")
    unsprung_mass_kg: float = Field(gt=0, description="wheel, hub and axle share, kg")
    suspension_stiffness_n_per_m: float = Field(ge=0, description="suspension spring, N/m")
    suspension_damping_n_s_per_m: float = Field(ge=0, description="suspension damper, N·s/m")
    tyre_stiffness_n_per_m: float = Field(ge=0, description="tyre vertical stiffness, N/m")
    tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="tyre damping, N·s/m")


class QuarterCar(VehicleModel):
    """Two-mass quarter car on one road input.

    ``ms z̈s + cs(żs − żu) + ks(zs − zu) = 0``,
    ``mu z̈u − cs(żs − żu) − ks(zs − zu) + ct(żu − u̇) + kt(zu − u) = 0``.

    Outputs: ``heave`` (zs), ``wheel`` (zu), ``suspension_travel`` (zs − zu, extension +),
    ``tyre_force`` (dynamic contact force increment kt(u − zu) + ct(u̇ − żu), N),
    ``tyre_load_ratio`` (that force over the static load).
    """

    model_type: ClassVar[str] = "quarter_car"
    dof_names: ClassVar[tuple[str, ...]] = ("zs", "zu")
    input_names: ClassVar[tuple[str, ...]] = ("wheel",)
    params_type: ClassVar[type[BaseModel]] = QuarterCarParams
    _params: QuarterCarParams

    def matrices(self) -> SystemMatrices:
        p = self._params
        ks, cs = p.suspension_stiffness_n_per_m, p.suspension_damping_n_s_per_m
        kt, ct = p.tyre_stiffness_n_per_m, p.tyre_damping_n_s_per_m
        M = np.diag([p.sprung_mass_kg, p.unsprung_mass_kg])
        K = np.array([[ks, -ks], [-ks, ks + kt]])
        C = np.array([[cs, -cs], [-cs, cs + ct]])
        return SystemMatrices(M, C, K, np.array([[0.0], [kt]]), np.array([[0.0], [ct]]))

    def input_offsets_m(self) -> np.ndarray:
        return np.zeros(1)

    def static_tyre_loads_n(self) -> np.ndarray:
        p = self._params
        return np.array([(p.sprung_mass_kg + p.unsprung_mass_kg) * G_ACCEL])

    def output_specs(self) -> dict[str, OutputSpec]:
        p = self._params
        kt, ct = p.tyre_stiffness_n_per_m, p.tyre_damping_n_s_per_m
        z2, z1 = np.zeros(2), np.zeros(1)
        w0 = self.static_tyre_loads_n()[0]
        return {
            "heave": OutputSpec("heave", "m", np.array([1.0, 0]), z2, z1, z1, "body displacement"),
            "wheel": OutputSpec("wheel", "m", np.array([0, 1.0]), z2, z1, z1, "wheel displacement"),
            "suspension_travel": OutputSpec(
                "suspension_travel", "m", np.array([1.0, -1.0]), z2, z1, z1,
                "suspension extension (body minus wheel)",
            ),
            "tyre_force": OutputSpec(
                "tyre_force", "N", np.array([0, -kt]), np.array([0, -ct]), np.array([kt]),
                np.array([ct]), "dynamic tyre force (compression +)",
            ),
            "tyre_load_ratio": OutputSpec(
                "tyre_load_ratio", "1", np.array([0, -kt]) / w0, np.array([0, -ct]) / w0,
                np.array([kt]) / w0, np.array([ct]) / w0, "dynamic tyre force / static load",
            ),
        }

    def label_mode(self, shape: np.ndarray, index: int) -> str:
        return "body bounce" if abs(shape[0]) >= abs(shape[1]) else "wheel hop"
