"""The paper's 4-DOF half car with two-point delayed road input (Barbosa 2012, §2, App. A)."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import BaseModel, Field

from roadvib.vehicle.base import G_ACCEL, OutputSpec, SystemMatrices, VehicleModel
from roadvib.vehicle.params import TwoAxleParams

__all__ = ["HalfCar", "HalfCarParams"]


class HalfCarParams(TwoAxleParams):
    """Half-car parameters (SI), per axle (suspension) and per wheel (tyre) as the paper's
    Table 1 reads for a half car.

    ``b`` is the distance from the body centre of gravity to the front axle, ``c`` to the
    rear axle; ``wheelbase_m`` (optional) must equal ``b + c``.
    """

    body_mass_kg: float = Field(gt=0, description="sprung (body) mass m3, kg")
    pitch_inertia_kg_m2: float = Field(gt=0, description="body pitch inertia J about the CG, kg·m²")
    cg_to_front_axle_m: float = Field(gt=0, description="b: CG to front axle, m")
    cg_to_rear_axle_m: float = Field(gt=0, description="c: CG to rear axle, m")
    wheelbase_m: float | None = Field(None, gt=0, description="L = b + c, m (optional check)")
    front_unsprung_mass_kg: float = Field(gt=0, description="m1, kg")
    rear_unsprung_mass_kg: float = Field(gt=0, description="m2, kg")
    front_suspension_stiffness_n_per_m: float = Field(ge=0, description="kf, N/m")
    rear_suspension_stiffness_n_per_m: float = Field(ge=0, description="kr, N/m")
    front_suspension_damping_n_s_per_m: float = Field(ge=0, description="cf, N·s/m")
    rear_suspension_damping_n_s_per_m: float = Field(ge=0, description="cr, N·s/m")
    front_tyre_stiffness_n_per_m: float = Field(ge=0, description="k1, N/m")
    rear_tyre_stiffness_n_per_m: float = Field(ge=0, description="k2, N/m")
    front_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="c1, N·s/m")
    rear_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="c2, N·s/m")


class HalfCar(VehicleModel):
    """Four-DOF half car: coordinates ``[z1, z2, z3, theta]`` (front and rear unsprung,
    body heave at the CG, body pitch nose-up +, rad). The rear wheel follows the front
    on the same track, ``L = b + c`` behind.

    Matrices as in the corrected Appendix A (see ``docs/method.md`` §1)::

        K = [[k1+kf, 0, −kf, −b kf], [0, k2+kr, −kr, c kr],
             [−kf, −kr, kf+kr, b kf − c kr], [−b kf, c kr, b kf − c kr, b² kf + c² kr]]

    Outputs: ``heave``, ``pitch``, ``front_unsprung``, ``rear_unsprung``, ``body_front``
    (z3 + bθ), ``body_rear`` (z3 − cθ), ``front_suspension_travel`` / ``rear_…``
    (body point minus wheel), ``front_tyre_force`` / ``rear_…`` (N, compression +),
    ``front_tyre_load_ratio`` / ``rear_…`` (over the static load); each with
    ``_velocity`` and ``_acceleration``.
    """

    model_type: ClassVar[str] = "half_car"
    dof_names: ClassVar[tuple[str, ...]] = ("z1", "z2", "z3", "theta")
    input_names: ClassVar[tuple[str, ...]] = ("front", "rear")
    params_type: ClassVar[type[BaseModel]] = HalfCarParams
    _params: HalfCarParams

    def matrices(self) -> SystemMatrices:
        p = self._params
        b, c = p.cg_to_front_axle_m, p.cg_to_rear_axle_m

        def pattern(sf: float, sr: float, t1: float, t2: float) -> np.ndarray:
            return np.array(
                [
                    [t1 + sf, 0.0, -sf, -b * sf],
                    [0.0, t2 + sr, -sr, c * sr],
                    [-sf, -sr, sf + sr, b * sf - c * sr],
                    [-b * sf, c * sr, b * sf - c * sr, b * b * sf + c * c * sr],
                ]
            )

        K = pattern(p.front_suspension_stiffness_n_per_m, p.rear_suspension_stiffness_n_per_m,
                    p.front_tyre_stiffness_n_per_m, p.rear_tyre_stiffness_n_per_m)
        C = pattern(p.front_suspension_damping_n_s_per_m, p.rear_suspension_damping_n_s_per_m,
                    p.front_tyre_damping_n_s_per_m, p.rear_tyre_damping_n_s_per_m)
        M = np.diag([p.front_unsprung_mass_kg, p.rear_unsprung_mass_kg, p.body_mass_kg,
                     p.pitch_inertia_kg_m2])
        Ku = np.zeros((4, 2))
        Cu = np.zeros((4, 2))
        Ku[0, 0], Ku[1, 1] = p.front_tyre_stiffness_n_per_m, p.rear_tyre_stiffness_n_per_m
        Cu[0, 0], Cu[1, 1] = p.front_tyre_damping_n_s_per_m, p.rear_tyre_damping_n_s_per_m
        return SystemMatrices(M, C, K, Ku, Cu)

    def input_offsets_m(self) -> np.ndarray:
        return np.array([0.0, self._params.L])

    def static_tyre_loads_n(self) -> np.ndarray:
        p = self._params
        L = p.L
        front = p.front_unsprung_mass_kg + p.body_mass_kg * p.cg_to_rear_axle_m / L
        rear = p.rear_unsprung_mass_kg + p.body_mass_kg * p.cg_to_front_axle_m / L
        return np.array([front, rear]) * G_ACCEL

    def output_specs(self) -> dict[str, OutputSpec]:
        p = self._params
        b, c = p.cg_to_front_axle_m, p.cg_to_rear_axle_m
        z4, z2 = np.zeros(4), np.zeros(2)
        e = np.eye(4)
        w = self.static_tyre_loads_n()
        specs = {
            "heave": OutputSpec("heave", "m", e[2], z4, z2, z2, "body heave at the CG (z3)"),
            "pitch": OutputSpec("pitch", "rad", e[3], z4, z2, z2, "body pitch, nose up + (θ)"),
            "front_unsprung": OutputSpec("front_unsprung", "m", e[0], z4, z2, z2, "front wheel (z1)"),
            "rear_unsprung": OutputSpec("rear_unsprung", "m", e[1], z4, z2, z2, "rear wheel (z2)"),
            "body_front": OutputSpec("body_front", "m", e[2] + b * e[3], z4, z2, z2,
                                     "body above the front axle (z3 + bθ)"),
            "body_rear": OutputSpec("body_rear", "m", e[2] - c * e[3], z4, z2, z2,
                                    "body above the rear axle (z3 − cθ)"),
            "front_suspension_travel": OutputSpec(
                "front_suspension_travel", "m", e[2] + b * e[3] - e[0], z4, z2, z2,
                "front suspension extension (z3 + bθ − z1)"),
            "rear_suspension_travel": OutputSpec(
                "rear_suspension_travel", "m", e[2] - c * e[3] - e[1], z4, z2, z2,
                "rear suspension extension (z3 − cθ − z2)"),
        }
        for j, (axle, k, cc) in enumerate(
            (("front", p.front_tyre_stiffness_n_per_m, p.front_tyre_damping_n_s_per_m),
             ("rear", p.rear_tyre_stiffness_n_per_m, p.rear_tyre_damping_n_s_per_m))
        ):
            uj = np.zeros(2)
            uj[j] = 1.0
            for suffix, scale, unit, what in (("force", 1.0, "N", "dynamic tyre force (compression +)"),
                                              ("load_ratio", 1.0 / w[j], "1", "dynamic tyre force / static load")):
                nm = f"{axle}_tyre_{suffix}"
                specs[nm] = OutputSpec(nm, unit, -k * e[j] * scale, -cc * e[j] * scale,
                                       k * uj * scale, cc * uj * scale, f"{axle} {what}")
        return specs

    def label_mode(self, shape: np.ndarray, index: int) -> str:
        p = self._params
        b, c = p.cg_to_front_axle_m, p.cg_to_rear_axle_m
        # compare motions in metres: pitch as the displacement it causes at the axles
        body = max(abs(shape[2] + b * shape[3]), abs(shape[2] - c * shape[3]))
        wheels = max(abs(shape[0]), abs(shape[1]))
        if body >= wheels:
            # node of the body motion, measured forward of the CG: z3 + x θ = 0
            ref = shape[2] if abs(shape[2]) > 0 else 1.0
            th = (shape[3] / ref).real
            if abs(th) < 1e-12:
                return "bounce"
            node = -1.0 / th
            return "pitch" if -c <= node <= b else "bounce"
        rel = shape[0] * np.conj(shape[1])
        if abs(shape[0]) < 0.05 * abs(shape[1]):
            return "wheel hop, rear"
        if abs(shape[1]) < 0.05 * abs(shape[0]):
            return "wheel hop, front"
        return "wheel hop, in phase" if rel.real > 0 else "wheel hop, anti-phase"
