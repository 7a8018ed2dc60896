"""Seven-DOF full car: body heave, pitch and roll on four corners, with anti-roll bars.

The body is rigid, its centre of gravity on the centre line; each corner has a
suspension spring and damper between the body point above the wheel and the unsprung
mass, and a tyre spring and damper to the road. Anti-roll bars (front and rear) resist
the difference of the left and right suspension deflections of their axle.

Axes: ``x`` forward, ``y`` to the left, ``z`` up. A body point at ``(x, y)`` from the CG
moves ``z + x θ + y φ`` with ``θ`` pitch (nose up +, as the half car) and ``φ`` roll
(left side up +), rad. Left wheels run on profile track 0, right wheels on track 1.

References
----------
.. [1] Gillespie, T. D. (1992). *Fundamentals of Vehicle Dynamics*, SAE, ch. 5
       (ride: pitch, bounce and roll of the sprung mass; roll stiffness of anti-roll bars).
.. [2] Barbosa, R. S. (2012). Vehicle vibration response subjected to longwave measured
       pavement irregularity. *J. Mech. Eng. Autom.* 2(2), 17–24 (the half car this
       model reduces to for identical left and right tracks).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from pydantic import BaseModel, Field

from roadvib.vehicle.base import G_ACCEL, OutputSpec, SystemMatrices, VehicleModel
from roadvib.vehicle.half import HalfCar, HalfCarParams
from roadvib.vehicle.params import TwoAxleParams

__all__ = ["CORNERS", "FullCar", "FullCarParams", "add_link"]

CORNERS = ("front_left", "front_right", "rear_left", "rear_right")
"""Corner names in the order of the unsprung coordinates and of the road inputs."""


def add_link(K: np.ndarray, a: np.ndarray, k: float) -> None:
    """Add a spring (or damper) of rate ``k`` acting on the deflection ``a·q`` to ``K``
    in place: its energy ``½ k (a·q)²`` contributes ``k a aᵀ``."""
    K += k * np.outer(a, a)


class FullCarParams(TwoAxleParams):
    """Full-car parameters (SI). Suspension, tyre and unsprung values are **per wheel**;
    anti-roll bars are the roll stiffness they add about the body, N·m/rad, for fixed wheels.
    """

    body_mass_kg: float = Field(gt=0, description="sprung (body) mass, kg")
    pitch_inertia_kg_m2: float = Field(gt=0, description="body pitch inertia about the CG, kg·m²")
    roll_inertia_kg_m2: float = Field(gt=0, description="body roll inertia about the CG, kg·m²")
    cg_to_front_axle_m: float = Field(gt=0, description="b: CG to front axle, m")
    cg_to_rear_axle_m: float = Field(gt=0, description="c: CG to rear axle, m")
    wheelbase_m: float | None = Field(None, gt=0, description="L = b + c, m (optional check)")
    front_track_m: float = Field(gt=0, description="front track width (wheel centre to centre), m")
    rear_track_m: float = Field(gt=0, description="rear track width, m")
    front_unsprung_mass_kg: float = Field(gt=0, description="per front wheel, kg")
    rear_unsprung_mass_kg: float = Field(gt=0, description="per rear wheel, kg")
    front_suspension_stiffness_n_per_m: float = Field(ge=0, description="per front wheel, N/m")
    rear_suspension_stiffness_n_per_m: float = Field(ge=0, description="per rear wheel, N/m")
    front_suspension_damping_n_s_per_m: float = Field(ge=0, description="per front wheel, N·s/m")
    rear_suspension_damping_n_s_per_m: float = Field(ge=0, description="per rear wheel, N·s/m")
    front_tyre_stiffness_n_per_m: float = Field(ge=0, description="per front tyre, N/m")
    rear_tyre_stiffness_n_per_m: float = Field(ge=0, description="per rear tyre, N/m")
    front_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="per front tyre, N·s/m")
    rear_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="per rear tyre, N·s/m")
    front_anti_roll_bar_n_m_per_rad: float = Field(0.0, ge=0, description="front bar roll stiffness, N·m/rad")
    rear_anti_roll_bar_n_m_per_rad: float = Field(0.0, ge=0, description="rear bar roll stiffness, N·m/rad")


class FullCar(VehicleModel):
    """Seven-DOF full car: coordinates ``[z_fl, z_fr, z_rl, z_rr, z, theta, phi]``
    (unsprung masses, body heave at the CG, pitch nose up +, roll left side up +).

    Road inputs ``front_left, front_right, rear_left, rear_right``; the rear wheels are
    ``L`` behind the front ones; left inputs on track 0, right on track 1. With the same
    road under both sides the roll mode is not excited and heave and pitch equal those
    of :meth:`half_car_equivalent`.

    Outputs: ``heave``, ``pitch``, ``roll``, ``<corner>_unsprung``, ``body_<corner>``
    (body point above each wheel), ``<corner>_suspension_travel`` (extension +),
    ``<corner>_tyre_force`` (N, compression +), ``<corner>_tyre_load_ratio``; each with
    ``_velocity`` and ``_acceleration``. Corners: ``front_left`` … ``rear_right``.
    """

    model_type: ClassVar[str] = "full_car"
    dof_names: ClassVar[tuple[str, ...]] = ("z_fl", "z_fr", "z_rl", "z_rr", "z", "theta", "phi")
    input_names: ClassVar[tuple[str, ...]] = CORNERS
    params_type: ClassVar[type[BaseModel]] = FullCarParams
    _params: FullCarParams

    # ------------------------------------------------------------------ geometry
    def corner_positions_m(self) -> np.ndarray:
        """``(x, y)`` of each corner from the CG, m, shape ``(4, 2)`` (x forward, y left)."""
        p = self._params
        b, c = p.cg_to_front_axle_m, p.cg_to_rear_axle_m
        tf, tr = p.front_track_m / 2, p.rear_track_m / 2
        return np.array([[b, tf], [b, -tf], [-c, tr], [-c, -tr]])

    def body_point_weights(self, x_m: float, y_m: float = 0.0) -> np.ndarray:
        """Weights ``w`` so that the vertical motion of the body point ``(x, y)`` (m from
        the CG, x forward, y left) is ``w·q``."""
        w = np.zeros(7)
        w[4], w[5], w[6] = 1.0, x_m, y_m
        return w

    def matrices(self) -> SystemMatrices:
        p = self._params
        e = np.eye(7)
        pos = self.corner_positions_m()
        ks = [p.front_suspension_stiffness_n_per_m] * 2 + [p.rear_suspension_stiffness_n_per_m] * 2
        cs = [p.front_suspension_damping_n_s_per_m] * 2 + [p.rear_suspension_damping_n_s_per_m] * 2
        kt = [p.front_tyre_stiffness_n_per_m] * 2 + [p.rear_tyre_stiffness_n_per_m] * 2
        ct = [p.front_tyre_damping_n_s_per_m] * 2 + [p.rear_tyre_damping_n_s_per_m] * 2
        K = np.zeros((7, 7))
        C = np.zeros((7, 7))
        Ku = np.zeros((7, 4))
        Cu = np.zeros((7, 4))
        travel = []
        for j in range(4):
            d = self.body_point_weights(*pos[j]) - e[j]  # suspension deflection (extension +)
            travel.append(d)
            add_link(K, d, ks[j])
            add_link(C, d, cs[j])
            add_link(K, e[j], kt[j])
            add_link(C, e[j], ct[j])
            Ku[j, j], Cu[j, j] = kt[j], ct[j]
        for (left, right), bar, track in (
            ((0, 1), p.front_anti_roll_bar_n_m_per_rad, p.front_track_m),
            ((2, 3), p.rear_anti_roll_bar_n_m_per_rad, p.rear_track_m),
        ):
            add_link(K, travel[left] - travel[right], bar / track**2)
        M = np.diag([p.front_unsprung_mass_kg] * 2 + [p.rear_unsprung_mass_kg] * 2
                    + [p.body_mass_kg, p.pitch_inertia_kg_m2, p.roll_inertia_kg_m2])
        return SystemMatrices(M, C, K, Ku, Cu)

    def input_offsets_m(self) -> np.ndarray:
        L = self._params.L
        return np.array([0.0, 0.0, L, L])

    def input_tracks(self) -> np.ndarray:
        return np.array([0, 1, 0, 1])

    def static_tyre_loads_n(self) -> np.ndarray:
        p = self._params
        front = p.front_unsprung_mass_kg + p.body_mass_kg * p.cg_to_rear_axle_m / p.L / 2
        rear = p.rear_unsprung_mass_kg + p.body_mass_kg * p.cg_to_front_axle_m / p.L / 2
        return np.array([front, front, rear, rear]) * G_ACCEL

    def output_specs(self) -> dict[str, OutputSpec]:
        p = self._params
        e = np.eye(7)
        z7, z4 = np.zeros(7), np.zeros(4)
        w0 = self.static_tyre_loads_n()
        kt = [p.front_tyre_stiffness_n_per_m] * 2 + [p.rear_tyre_stiffness_n_per_m] * 2
        ct = [p.front_tyre_damping_n_s_per_m] * 2 + [p.rear_tyre_damping_n_s_per_m] * 2
        specs = {
            "heave": OutputSpec("heave", "m", e[4], z7, z4, z4, "body heave at the CG (z)"),
            "pitch": OutputSpec("pitch", "rad", e[5], z7, z4, z4, "body pitch, nose up + (θ)"),
            "roll": OutputSpec("roll", "rad", e[6], z7, z4, z4, "body roll, left side up + (φ)"),
        }
        for j, (corner, (x, y)) in enumerate(zip(CORNERS, self.corner_positions_m(), strict=True)):
            bp = self.body_point_weights(x, y)
            uj = np.zeros(4)
            uj[j] = 1.0
            words = corner.replace("_", " ")
            specs[f"{corner}_unsprung"] = OutputSpec(f"{corner}_unsprung", "m", e[j], z7, z4, z4,
                                                     f"{words} wheel")
            specs[f"body_{corner}"] = OutputSpec(f"body_{corner}", "m", bp, z7, z4, z4,
                                                 f"body above the {words} wheel")
            specs[f"{corner}_suspension_travel"] = OutputSpec(
                f"{corner}_suspension_travel", "m", bp - e[j], z7, z4, z4,
                f"{words} suspension extension (body point minus wheel)")
            for suffix, scale, unit, what in (("force", 1.0, "N", "dynamic tyre force (compression +)"),
                                              ("load_ratio", 1.0 / w0[j], "1", "dynamic tyre force / static load")):
                nm = f"{corner}_tyre_{suffix}"
                specs[nm] = OutputSpec(nm, unit, -kt[j] * e[j] * scale, -ct[j] * e[j] * scale,
                                       kt[j] * uj * scale, ct[j] * uj * scale, f"{words} {what}")
        return specs

    def label_mode(self, shape: np.ndarray, index: int) -> str:
        p = self._params
        a = np.abs(shape)
        heave = a[4]
        pitch = a[5] * max(p.cg_to_front_axle_m, p.cg_to_rear_axle_m)
        roll = a[6] * max(p.front_track_m, p.rear_track_m) / 2
        body = max(heave, pitch, roll)
        if body >= a[:4].max():
            return ("bounce", "pitch", "roll")[int(np.argmax([heave, pitch, roll]))]
        front, rear = max(a[0], a[1]), max(a[2], a[3])
        if front < 0.3 * rear or rear < 0.3 * front:
            axle, (lw, rw) = ("front", (0, 1)) if front > rear else ("rear", (2, 3))
            in_phase = (shape[lw] * np.conj(shape[rw])).real > 0
            return f"{axle} axle hop" if in_phase else f"{axle} axle tramp"
        return "wheel hop"

    # ------------------------------------------------------------------ reductions
    def half_car_equivalent(self) -> HalfCar:
        """The half car with the lumped per-axle parameters (twice each per-wheel value):
        its heave and pitch responses equal this car's for identical left and right tracks."""
        p = self._params
        return HalfCar(
            HalfCarParams(
                body_mass_kg=p.body_mass_kg,
                pitch_inertia_kg_m2=p.pitch_inertia_kg_m2,
                cg_to_front_axle_m=p.cg_to_front_axle_m,
                cg_to_rear_axle_m=p.cg_to_rear_axle_m,
                front_unsprung_mass_kg=2 * p.front_unsprung_mass_kg,
                rear_unsprung_mass_kg=2 * p.rear_unsprung_mass_kg,
                front_suspension_stiffness_n_per_m=2 * p.front_suspension_stiffness_n_per_m,
                rear_suspension_stiffness_n_per_m=2 * p.rear_suspension_stiffness_n_per_m,
                front_suspension_damping_n_s_per_m=2 * p.front_suspension_damping_n_s_per_m,
                rear_suspension_damping_n_s_per_m=2 * p.rear_suspension_damping_n_s_per_m,
                front_tyre_stiffness_n_per_m=2 * p.front_tyre_stiffness_n_per_m,
                rear_tyre_stiffness_n_per_m=2 * p.rear_tyre_stiffness_n_per_m,
                front_tyre_damping_n_s_per_m=2 * p.front_tyre_damping_n_s_per_m,
                rear_tyre_damping_n_s_per_m=2 * p.rear_tyre_damping_n_s_per_m,
            ),
            name=f"{self.name}-half",
            description=f"half car lumped from {self.name}",
        )
