"""Planar (pitch-plane) trucks and buses: a rigid body in heave and pitch on two or three
axles; the rear tandem either with independent axles or on a walking beam (bogie).

The models are planar: each axle lumps its left and right wheels (per-axle values) and
all inputs run on one wheel path (profile track 0); roll is not modelled. Positions are
measured from the body centre of gravity, forward +; body pitch is nose up +, so a body
point ``x`` forward of the CG moves ``z + x θ``.

Walking beam: a rigid beam pivoted on the body through the bogie suspension at
``x_p``, carrying two axles ``± s/2`` from the pivot; its coordinates are the pivot
heave ``z_b`` and the beam pitch ``β`` (front up +), so the two axles share the load
equally and the beam pitches over short waves (Cebon 1999, §3.3 and ch. 5).

References
----------
.. [1] Cebon, D. (1999). *Handbook of Vehicle-Road Interaction*. Swets & Zeitlinger,
       ch. 3 (suspension types incl. walking beam) and ch. 5 (pitch-plane models).
.. [2] Gillespie, T. D. (1992). *Fundamentals of Vehicle Dynamics*, SAE, ch. 5.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, Field

from roadvib.vehicle.base import G_ACCEL, OutputSpec, SystemMatrices, VehicleModel
from roadvib.vehicle.params import VehicleParams

__all__ = [
    "ThreeAxleTruck",
    "ThreeAxleTruckParams",
    "TwoAxleTruck",
    "TwoAxleTruckParams",
    "WalkingBeamTruck",
    "WalkingBeamTruckParams",
]


@dataclass(frozen=True)
class _Contact:
    """A tyre: its road input, its contact weights over the coordinates, rates."""

    name: str
    x: float  # position from the CG, forward +, m
    w: np.ndarray
    k: float
    c: float


def _assemble(n: int, links: list[tuple[np.ndarray, float, float]], contacts: list[_Contact],
              masses: list[float]) -> SystemMatrices:
    """M, C, K, Ku, Cu from suspension links ``(deflection weights, k, c)`` and tyres."""
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    for a, k, c in links:
        K += k * np.outer(a, a)
        C += c * np.outer(a, a)
    m = len(contacts)
    Ku = np.zeros((n, m))
    Cu = np.zeros((n, m))
    for j, t in enumerate(contacts):
        K += t.k * np.outer(t.w, t.w)
        C += t.c * np.outer(t.w, t.w)
        Ku[:, j] = t.k * t.w
        Cu[:, j] = t.c * t.w
    return SystemMatrices(np.diag(masses), C, K, Ku, Cu)


def static_loads_from_stiffness(M: np.ndarray, K: np.ndarray, Ku: np.ndarray,
                                translational: np.ndarray) -> np.ndarray:
    """Static tyre loads, N, from the static deflection under gravity ``K q = −g m``.

    ``translational`` flags the coordinates that are vertical translations (gravity acts
    on them; rotations are about the centres of gravity, so gravity gives no moment).
    The tyre load ``j`` is the compression ``−Ku[:, j]·q`` (its sum is the total weight).
    """
    f = -G_ACCEL * np.diag(M) * translational
    q = np.linalg.solve(K, f)
    return -(Ku.T @ q)


class _PlanarTruck(VehicleModel):
    """Shared machinery: subclasses give coordinates, links and tyres via :meth:`_layout`."""

    _body: ClassVar[tuple[int, int]]  # indices of body heave and pitch

    def _layout(self) -> tuple[list[tuple[np.ndarray, float, float]], list[_Contact], list[float]]:
        raise NotImplementedError

    def _n(self) -> int:
        return len(self.dof_names)

    def body_point_weights(self, x_m: float, y_m: float = 0.0) -> np.ndarray:
        """Weights ``w`` so that the body point ``x_m`` forward of the CG moves ``w·q``
        (``y_m`` is ignored: planar model)."""
        w = np.zeros(self._n())
        z, th = self._body
        w[z], w[th] = 1.0, x_m
        return w

    def matrices(self) -> SystemMatrices:
        links, contacts, masses = self._layout()
        return _assemble(self._n(), links, contacts, masses)

    def input_offsets_m(self) -> np.ndarray:
        _, contacts, _ = self._layout()
        x = np.array([t.x for t in contacts])
        return x[0] - x

    def static_tyre_loads_n(self) -> np.ndarray:
        M, _, K, Ku, _ = self.matrices()
        trans = np.array([0.0 if d in ("theta", "beta") else 1.0 for d in self.dof_names])
        return static_loads_from_stiffness(M, K, Ku, trans)

    def output_specs(self) -> dict[str, OutputSpec]:
        n = self._n()
        e = np.eye(n)
        links, contacts, _ = self._layout()
        m = len(contacts)
        zn, zm = np.zeros(n), np.zeros(m)
        z, th = self._body
        specs = {
            "heave": OutputSpec("heave", "m", e[z], zn, zm, zm, "body heave at the CG"),
            "pitch": OutputSpec("pitch", "rad", e[th], zn, zm, zm, "body pitch, nose up +"),
        }
        for name, (a, _k, _c) in zip(self._link_names(), links, strict=True):
            specs[f"{name}_suspension_travel"] = OutputSpec(
                f"{name}_suspension_travel", "m", a, zn, zm, zm, f"{name} suspension extension")
        for i, d in enumerate(self.dof_names):
            if i not in self._body:
                nm = self._dof_output(d)
                specs[nm] = OutputSpec(nm, "rad" if d == "beta" else "m", e[i], zn, zm, zm,
                                       f"{nm.replace('_', ' ')} ({d})")
        w0 = self.static_tyre_loads_n()
        for j, t in enumerate(contacts):
            bp = self.body_point_weights(t.x)
            specs[f"body_{t.name}"] = OutputSpec(f"body_{t.name}", "m", bp, zn, zm, zm,
                                                 f"body above the {t.name.replace('_', ' ')}")
            uj = np.zeros(m)
            uj[j] = 1.0
            for suffix, scale, unit, what in (("force", 1.0, "N", "dynamic tyre force (compression +)"),
                                              ("load_ratio", 1.0 / w0[j], "1", "dynamic tyre force / static load")):
                nm = f"{t.name}_tyre_{suffix}"
                specs[nm] = OutputSpec(nm, unit, -t.k * t.w * scale, -t.c * t.w * scale,
                                       t.k * uj * scale, t.c * uj * scale, f"{t.name.replace('_', ' ')} {what}")
        return specs

    def _link_names(self) -> list[str]:
        raise NotImplementedError

    def _dof_output(self, dof: str) -> str:
        return {"z_b": "bogie", "beta": "bogie_pitch"}.get(dof, dof.removeprefix("z_") + "_unsprung")

    def label_mode(self, shape: np.ndarray, index: int) -> str:
        z, th = self._body
        _, contacts, _ = self._layout()
        xs = [t.x for t in contacts]
        body = max(abs(shape[z] + x * shape[th]) for x in xs)
        others = [i for i in range(self._n()) if i not in self._body]
        axle = {i: abs(shape[i]) for i in others}
        for i in others:
            if self.dof_names[i] == "beta":
                axle[i] = abs(shape[i]) * self._beta_arm()
        if body >= max(axle.values()):
            ref = shape[z] if abs(shape[z]) > 0 else 1.0
            rot = (shape[th] / ref).real
            if abs(rot) < 1e-12:
                return "bounce"
            node = -1.0 / rot
            return "pitch" if min(xs) <= node <= max(xs) else "bounce"
        i = max(axle, key=lambda k: axle[k])
        name = self._dof_output(self.dof_names[i]).removesuffix("_unsprung")
        if name == "bogie_pitch":
            return "bogie pitch"
        return "bogie hop" if name == "bogie" else f"{name} axle hop"

    def _beta_arm(self) -> float:
        return 1.0


class TwoAxleTruckParams(VehicleParams):
    """Two-axle truck or bus, planar, **per axle** values (both wheels of an axle lumped)."""

    body_mass_kg: float = Field(gt=0, description="sprung mass (chassis, cab, body, payload), kg")
    pitch_inertia_kg_m2: float = Field(gt=0, description="sprung pitch inertia about the CG, kg·m²")
    cg_to_front_axle_m: float = Field(gt=0, description="CG to front axle, m")
    cg_to_rear_axle_m: float = Field(gt=0, description="CG to rear axle, m")
    front_unsprung_mass_kg: float = Field(gt=0, description="front axle with wheels, kg")
    front_suspension_stiffness_n_per_m: float = Field(ge=0, description="front axle, both sides, N/m")
    front_suspension_damping_n_s_per_m: float = Field(ge=0, description="front axle, N·s/m")
    front_tyre_stiffness_n_per_m: float = Field(ge=0, description="front axle tyres together, N/m")
    front_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="front axle tyres, N·s/m")
    rear_unsprung_mass_kg: float = Field(gt=0, description="rear axle with wheels, kg")
    rear_suspension_stiffness_n_per_m: float = Field(ge=0, description="rear axle, both sides, N/m")
    rear_suspension_damping_n_s_per_m: float = Field(ge=0, description="rear axle, N·s/m")
    rear_tyre_stiffness_n_per_m: float = Field(ge=0, description="rear axle tyres together, N/m")
    rear_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="rear axle tyres, N·s/m")


class TwoAxleTruck(_PlanarTruck):
    """Two-axle truck or bus: coordinates ``[z_front, z_rear, z, theta]`` (axles, body heave
    at the CG, body pitch nose up +). Inputs ``front_axle``, ``rear_axle``.

    Outputs: ``heave``, ``pitch``, ``front_unsprung``, ``rear_unsprung``,
    ``body_front_axle``, ``body_rear_axle``, ``front_suspension_travel``,
    ``rear_suspension_travel``, ``<axle>_tyre_force`` and ``<axle>_tyre_load_ratio``.
    """

    model_type: ClassVar[str] = "truck_2axle"
    dof_names: ClassVar[tuple[str, ...]] = ("z_front", "z_rear", "z", "theta")
    input_names: ClassVar[tuple[str, ...]] = ("front_axle", "rear_axle")
    params_type: ClassVar[type[BaseModel]] = TwoAxleTruckParams
    _body: ClassVar[tuple[int, int]] = (2, 3)
    _params: TwoAxleTruckParams

    def _link_names(self) -> list[str]:
        return ["front", "rear"]

    def _layout(self) -> tuple[Any, ...]:
        p = self._params
        e = np.eye(4)
        xf, xr = p.cg_to_front_axle_m, -p.cg_to_rear_axle_m
        links = [
            (self.body_point_weights(xf) - e[0], p.front_suspension_stiffness_n_per_m,
             p.front_suspension_damping_n_s_per_m),
            (self.body_point_weights(xr) - e[1], p.rear_suspension_stiffness_n_per_m,
             p.rear_suspension_damping_n_s_per_m),
        ]
        contacts = [
            _Contact("front_axle", xf, e[0], p.front_tyre_stiffness_n_per_m, p.front_tyre_damping_n_s_per_m),
            _Contact("rear_axle", xr, e[1], p.rear_tyre_stiffness_n_per_m, p.rear_tyre_damping_n_s_per_m),
        ]
        return links, contacts, [p.front_unsprung_mass_kg, p.rear_unsprung_mass_kg, p.body_mass_kg,
                                 p.pitch_inertia_kg_m2]


class ThreeAxleTruckParams(VehicleParams):
    """Three-axle truck with independently sprung axles (front + second + third), planar,
    per-axle values. The second and third axle may differ (e.g. a lighter tag axle)."""

    body_mass_kg: float = Field(gt=0, description="sprung mass, kg")
    pitch_inertia_kg_m2: float = Field(gt=0, description="sprung pitch inertia about the CG, kg·m²")
    cg_to_front_axle_m: float = Field(gt=0, description="CG to front axle, m")
    cg_to_second_axle_m: float = Field(description="CG to second axle (behind the CG +), m")
    cg_to_third_axle_m: float = Field(description="CG to third axle (behind +, >= second), m")
    front_unsprung_mass_kg: float = Field(gt=0, description="front axle, kg")
    front_suspension_stiffness_n_per_m: float = Field(ge=0, description="front axle, N/m")
    front_suspension_damping_n_s_per_m: float = Field(ge=0, description="front axle, N·s/m")
    front_tyre_stiffness_n_per_m: float = Field(ge=0, description="front axle tyres, N/m")
    front_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="front axle tyres, N·s/m")
    second_unsprung_mass_kg: float = Field(gt=0, description="second axle, kg")
    second_suspension_stiffness_n_per_m: float = Field(ge=0, description="second axle, N/m")
    second_suspension_damping_n_s_per_m: float = Field(ge=0, description="second axle, N·s/m")
    second_tyre_stiffness_n_per_m: float = Field(ge=0, description="second axle tyres, N/m")
    second_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="second axle tyres, N·s/m")
    third_unsprung_mass_kg: float = Field(gt=0, description="third axle, kg")
    third_suspension_stiffness_n_per_m: float = Field(ge=0, description="third axle, N/m")
    third_suspension_damping_n_s_per_m: float = Field(ge=0, description="third axle, N·s/m")
    third_tyre_stiffness_n_per_m: float = Field(ge=0, description="third axle tyres, N/m")
    third_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="third axle tyres, N·s/m")


class ThreeAxleTruck(_PlanarTruck):
    """Three-axle truck with independent tandem: coordinates ``[z_front, z_second,
    z_third, z, theta]``; inputs ``front_axle``, ``second_axle``, ``third_axle``.
    Static axle loads follow from the spring rates (the structure is statically
    indeterminate)."""

    model_type: ClassVar[str] = "truck_3axle"
    dof_names: ClassVar[tuple[str, ...]] = ("z_front", "z_second", "z_third", "z", "theta")
    input_names: ClassVar[tuple[str, ...]] = ("front_axle", "second_axle", "third_axle")
    params_type: ClassVar[type[BaseModel]] = ThreeAxleTruckParams
    _body: ClassVar[tuple[int, int]] = (3, 4)
    _params: ThreeAxleTruckParams

    def _link_names(self) -> list[str]:
        return ["front", "second", "third"]

    def _layout(self) -> tuple[Any, ...]:
        p = self._params
        e = np.eye(5)
        xs = (p.cg_to_front_axle_m, -p.cg_to_second_axle_m, -p.cg_to_third_axle_m)
        links, contacts, masses = [], [], []
        for i, (axle, x) in enumerate(zip(("front", "second", "third"), xs, strict=True)):
            v = {f: getattr(p, f"{axle}_{f}") for f in (
                "suspension_stiffness_n_per_m", "suspension_damping_n_s_per_m", "tyre_stiffness_n_per_m",
                "tyre_damping_n_s_per_m", "unsprung_mass_kg")}
            links.append((self.body_point_weights(x) - e[i], v["suspension_stiffness_n_per_m"],
                          v["suspension_damping_n_s_per_m"]))
            contacts.append(_Contact(f"{axle}_axle", x, e[i], v["tyre_stiffness_n_per_m"],
                                     v["tyre_damping_n_s_per_m"]))
            masses.append(v["unsprung_mass_kg"])
        return links, contacts, [*masses, p.body_mass_kg, p.pitch_inertia_kg_m2]

    def _check_stable(self) -> None:
        p = self._params
        if p.cg_to_third_axle_m < p.cg_to_second_axle_m:
            from roadvib.errors import ParameterError

            raise ParameterError("cg_to_third_axle_m", "the third axle must not be ahead of the second")
        super()._check_stable()


class WalkingBeamTruckParams(VehicleParams):
    """Three-axle truck whose rear tandem sits on a walking beam (bogie), planar."""

    body_mass_kg: float = Field(gt=0, description="sprung mass, kg")
    pitch_inertia_kg_m2: float = Field(gt=0, description="sprung pitch inertia about the CG, kg·m²")
    cg_to_front_axle_m: float = Field(gt=0, description="CG to front axle, m")
    cg_to_bogie_pivot_m: float = Field(gt=0, description="CG to the bogie pivot (behind +), m")
    bogie_axle_spread_m: float = Field(gt=0, description="distance between the two bogie axles, m")
    front_unsprung_mass_kg: float = Field(gt=0, description="front axle, kg")
    front_suspension_stiffness_n_per_m: float = Field(ge=0, description="front axle, N/m")
    front_suspension_damping_n_s_per_m: float = Field(ge=0, description="front axle, N·s/m")
    front_tyre_stiffness_n_per_m: float = Field(ge=0, description="front axle tyres, N/m")
    front_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="front axle tyres, N·s/m")
    bogie_mass_kg: float = Field(gt=0, description="beam with both axles and wheels, kg")
    bogie_pitch_inertia_kg_m2: float = Field(gt=0, description="bogie pitch inertia about the pivot, kg·m²")
    bogie_suspension_stiffness_n_per_m: float = Field(ge=0, description="spring body-pivot, N/m")
    bogie_suspension_damping_n_s_per_m: float = Field(ge=0, description="damper body-pivot, N·s/m")
    bogie_tyre_stiffness_n_per_m: float = Field(ge=0, description="per bogie axle (its tyres), N/m")
    bogie_tyre_damping_n_s_per_m: float = Field(0.0, ge=0, description="per bogie axle, N·s/m")


class WalkingBeamTruck(_PlanarTruck):
    """Three-axle truck with walking-beam tandem: coordinates ``[z_front, z_b, beta, z,
    theta]`` (front axle, bogie pivot heave, bogie pitch front up +, body heave, body
    pitch); inputs ``front_axle``, ``bogie_front_axle``, ``bogie_rear_axle``.

    Extra outputs: ``bogie`` (pivot heave), ``bogie_pitch``, ``bogie_suspension_travel``.
    """

    model_type: ClassVar[str] = "truck_3axle_walking_beam"
    dof_names: ClassVar[tuple[str, ...]] = ("z_front", "z_b", "beta", "z", "theta")
    input_names: ClassVar[tuple[str, ...]] = ("front_axle", "bogie_front_axle", "bogie_rear_axle")
    params_type: ClassVar[type[BaseModel]] = WalkingBeamTruckParams
    _body: ClassVar[tuple[int, int]] = (3, 4)
    _params: WalkingBeamTruckParams

    def _link_names(self) -> list[str]:
        return ["front", "bogie"]

    def _beta_arm(self) -> float:
        return self._params.bogie_axle_spread_m / 2

    def _layout(self) -> tuple[Any, ...]:
        p = self._params
        e = np.eye(5)
        xf, xp, s = p.cg_to_front_axle_m, -p.cg_to_bogie_pivot_m, p.bogie_axle_spread_m / 2
        links = [
            (self.body_point_weights(xf) - e[0], p.front_suspension_stiffness_n_per_m,
             p.front_suspension_damping_n_s_per_m),
            (self.body_point_weights(xp) - e[1], p.bogie_suspension_stiffness_n_per_m,
             p.bogie_suspension_damping_n_s_per_m),
        ]
        kt, ct = p.bogie_tyre_stiffness_n_per_m, p.bogie_tyre_damping_n_s_per_m
        contacts = [
            _Contact("front_axle", xf, e[0], p.front_tyre_stiffness_n_per_m, p.front_tyre_damping_n_s_per_m),
            _Contact("bogie_front_axle", xp + s, e[1] + s * e[2], kt, ct),
            _Contact("bogie_rear_axle", xp - s, e[1] - s * e[2], kt, ct),
        ]
        return links, contacts, [p.front_unsprung_mass_kg, p.bogie_mass_kg, p.bogie_pitch_inertia_kg_m2,
                                 p.body_mass_kg, p.pitch_inertia_kg_m2]
