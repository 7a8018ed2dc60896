"""A seat with a seated occupant, mounted at a point of any host vehicle's body.

The seat is a mass on a spring and damper standing on the host body point ``(x, y)``
from the CG (the *floor*); the occupant sits on the seat mass. The composite is built
generically from the host's matrices: the host's coordinates ``q_h`` are extended with
the seat and occupant coordinates, and a link of rate ``k`` on the deflection
``z_seat − w·q_h`` (``w`` the weights of the floor point) adds ``k [w; −1][w; −1]ᵀ``.
The host's road inputs, delays and tracks are unchanged, so every analysis of the host
works on the seated vehicle, with the seat outputs added.

Occupant models
---------------
``wan_schimmels_1995``
    The four-mass seated-human model of Wan & Schimmels [1]_: pelvis/thighs ``m1`` on the
    seat through ``k1, c1`` (buttock tissue), viscera ``m2`` on ``m1`` (``k2, c2``), upper
    torso ``m3`` on ``m2`` (``k3, c3``) and on ``m1`` (``k5, c5``, the spine), head ``m4``
    on ``m3`` (``k4, c4``). Default values as reproduced in the literature on this
    model (e.g. [2]_): m = 36, 5.5, 15, 4.17 kg; k = 49 340, 20 000, 10 000, 134 400,
    192 000 N/m; c = 2 475, 330, 200, 250, 909.1 N·s/m. Its seat-to-head transmissibility
    and apparent mass peak near 4–6 Hz, the seated-human resonance (ISO 5982:2001 [3]_).
``rigid``
    The occupant as a rigid mass added to the seat mass (the classic seat check).

References
----------
.. [1] Wan, Y. & Schimmels, J. M. (1995). A simple model that captures the essential
       dynamics of a seated human exposed to whole body vibration. *Advances in
       Bioengineering*, ASME BED-31, 333–334.
.. [2] Abbas, W., Abouelatta, O. B., El-Azab, M., Elsaidy, M. & Megahed, A. A. (2010).
       Optimization of biodynamic seated human models using genetic algorithms.
       *Engineering* 2, 710–719 (Table 1 lists the Wan–Schimmels values).
.. [3] ISO 5982:2001 Mechanical vibration and shock — Range of idealized values to
       characterize seated-body biodynamic response under vertical vibration.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, Field

from roadvib.errors import ParameterError
from roadvib.vehicle.base import G_ACCEL, OutputSpec, SystemMatrices, VehicleModel
from roadvib.vehicle.params import VehicleParams
from roadvib.vocab import OccupantModel

__all__ = ["SeatParams", "SeatedVehicle", "body_point_weights"]



def body_point_weights(host: VehicleModel, x_m: float, y_m: float = 0.0) -> np.ndarray:
    """Weights ``w`` over the host coordinates such that its body point ``(x, y)`` (m from
    the CG, x forward, y left) moves ``w·q`` vertically.

    Uses the host's own ``body_point_weights`` when it has one (full car, trucks, seated
    vehicles); the half car (``z3 + x θ``, y ignored) and quarter car (``zs``) are known here.
    """
    fn = getattr(host, "body_point_weights", None)
    if fn is not None:
        return np.asarray(fn(x_m, y_m), dtype=float)
    n = len(host.dof_names)
    w = np.zeros(n)
    if host.model_type == "half_car":
        w[2], w[3] = 1.0, x_m
    elif host.model_type == "quarter_car":
        w[0] = 1.0
    else:
        raise ParameterError("host", f"{host.model_type} has no body point to mount a seat on")
    return w


class SeatParams(VehicleParams):
    """Seat and occupant on a host vehicle (SI). ``host`` is a built-in vehicle name or a
    vehicle TOML path (relative paths from the working directory)."""

    host: str = Field(description="host vehicle: built-in name or TOML path")
    seat_x_from_cg_m: float = Field(description="seat position forward of the host CG, m")
    seat_y_from_cg_m: float = Field(0.0, description="seat position left of the centre line, m")
    seat_mass_kg: float = Field(gt=0, description="seat frame and cushion (moving part), kg")
    seat_stiffness_n_per_m: float = Field(gt=0, description="seat suspension/cushion spring, N/m")
    seat_damping_n_s_per_m: float = Field(ge=0, description="seat damper, N·s/m")
    occupant: OccupantModel = Field("wan_schimmels_1995", description="occupant model")
    occupant_mass_kg: float = Field(75.0, gt=0, description="rigid occupant mass (occupant = rigid), kg")
    ws_m1_kg: float = Field(36.0, gt=0, description="Wan-Schimmels pelvis and thighs, kg")
    ws_m2_kg: float = Field(5.5, gt=0, description="Wan-Schimmels viscera, kg")
    ws_m3_kg: float = Field(15.0, gt=0, description="Wan-Schimmels upper torso, kg")
    ws_m4_kg: float = Field(4.17, gt=0, description="Wan-Schimmels head, kg")
    ws_k1_n_per_m: float = Field(49340.0, gt=0, description="seat-pelvis, N/m")
    ws_k2_n_per_m: float = Field(20000.0, gt=0, description="pelvis-viscera, N/m")
    ws_k3_n_per_m: float = Field(10000.0, gt=0, description="viscera-torso, N/m")
    ws_k4_n_per_m: float = Field(134400.0, gt=0, description="torso-head, N/m")
    ws_k5_n_per_m: float = Field(192000.0, gt=0, description="pelvis-torso (spine), N/m")
    ws_c1_n_s_per_m: float = Field(2475.0, ge=0, description="seat-pelvis, N·s/m")
    ws_c2_n_s_per_m: float = Field(330.0, ge=0, description="pelvis-viscera, N·s/m")
    ws_c3_n_s_per_m: float = Field(200.0, ge=0, description="viscera-torso, N·s/m")
    ws_c4_n_s_per_m: float = Field(250.0, ge=0, description="torso-head, N·s/m")
    ws_c5_n_s_per_m: float = Field(909.1, ge=0, description="pelvis-torso, N·s/m")


_WS_DOFS = ("z_pelvis", "z_viscera", "z_torso", "z_head")
_WS_OUT = ("occupant_pelvis", "occupant_viscera", "occupant_torso", "occupant_head")


def _occupant(p: SeatParams) -> tuple[list[float], list[tuple[int, int, float, float]]]:
    """Seat-occupant masses (index 0 = seat) and links ``(i, j, k, c)``, ``j = −1`` the floor."""
    if p.occupant == "rigid":
        return [p.seat_mass_kg + p.occupant_mass_kg], [(0, -1, p.seat_stiffness_n_per_m, p.seat_damping_n_s_per_m)]
    masses = [p.seat_mass_kg, p.ws_m1_kg, p.ws_m2_kg, p.ws_m3_kg, p.ws_m4_kg]
    links = [
        (0, -1, p.seat_stiffness_n_per_m, p.seat_damping_n_s_per_m),
        (1, 0, p.ws_k1_n_per_m, p.ws_c1_n_s_per_m),
        (2, 1, p.ws_k2_n_per_m, p.ws_c2_n_s_per_m),
        (3, 2, p.ws_k3_n_per_m, p.ws_c3_n_s_per_m),
        (4, 3, p.ws_k4_n_per_m, p.ws_c4_n_s_per_m),
        (3, 1, p.ws_k5_n_per_m, p.ws_c5_n_s_per_m),
    ]
    return masses, links


class SeatedVehicle(VehicleModel):
    """A host vehicle with a seat and occupant at ``(seat_x_from_cg_m, seat_y_from_cg_m)``.

    Coordinates: the host's, then ``z_seat`` and (Wan–Schimmels) ``z_pelvis, z_viscera,
    z_torso, z_head``. Outputs: the host's, plus ``seat`` (seat pan, where ISO 2631-1
    measures), ``seat_floor`` (the host body point under the seat), ``seat_travel``
    (seat minus floor) and ``occupant_pelvis`` … ``occupant_head``; each with
    ``_velocity`` and ``_acceleration``.
    """

    model_type: ClassVar[str] = "seated"
    params_type: ClassVar[type[BaseModel]] = SeatParams
    _params: SeatParams

    def __init__(self, params: SeatParams, *, name: str = "", description: str = "",
                 host: VehicleModel | None = None) -> None:
        from roadvib.vehicle.library import load_vehicle

        self._host = host if host is not None else load_vehicle(params.host)
        masses, _ = _occupant(params)
        extra = ("z_seat", *(_WS_DOFS if len(masses) > 1 else ()))
        self.dof_names = (*self._host.dof_names, *extra)  # type: ignore[misc]
        self.input_names = self._host.input_names  # type: ignore[misc]
        super().__init__(params, name=name, description=description)

    @property
    def host(self) -> VehicleModel:
        """The host vehicle."""
        return self._host

    def _from_params(self, params: Any) -> VehicleModel:
        # keep the loaded host unless the host itself changed
        host = self._host if params.host == self._params.host else None
        return SeatedVehicle(params, name=self._name, description=self._description, host=host)

    # ------------------------------------------------------------------ matrices
    def _floor(self) -> np.ndarray:
        p = self._params
        return body_point_weights(self._host, p.seat_x_from_cg_m, p.seat_y_from_cg_m)

    def matrices(self) -> SystemMatrices:
        Mh, Ch, Kh, Kuh, Cuh = self._host.matrices()
        nh, m = Kuh.shape
        masses, links = _occupant(self._params)
        ns = len(masses)
        n = nh + ns
        M = np.zeros((n, n))
        M[:nh, :nh] = Mh
        M[nh:, nh:] = np.diag(masses)
        K = np.zeros((n, n))
        C = np.zeros((n, n))
        K[:nh, :nh], C[:nh, :nh] = Kh, Ch
        floor = np.concatenate([self._floor(), np.zeros(ns)])
        for i, j, k, c in links:
            a = np.zeros(n)
            a[nh + i] = 1.0
            a -= floor if j < 0 else np.eye(n)[nh + j]
            K += k * np.outer(a, a)
            C += c * np.outer(a, a)
        Ku = np.vstack([Kuh, np.zeros((ns, m))])
        Cu = np.vstack([Cuh, np.zeros((ns, m))])
        return SystemMatrices(M, C, K, Ku, Cu)

    def input_offsets_m(self) -> np.ndarray:
        return self._host.input_offsets_m()

    def input_tracks(self) -> np.ndarray:
        return self._host.input_tracks()

    def static_tyre_loads_n(self) -> np.ndarray:
        """Host loads plus the seat and occupant weight shared as the host's own static
        loads respond to a point weight at the seat (via the host stiffness)."""
        _, _, Kh, Kuh, _ = self._host.matrices()
        masses, _ = _occupant(self._params)
        q = np.linalg.solve(Kh, -G_ACCEL * sum(masses) * self._floor())
        return self._host.static_tyre_loads_n() - Kuh.T @ q

    def body_point_weights(self, x_m: float, y_m: float = 0.0) -> np.ndarray:
        """Host body point weights padded with zeros for the seat coordinates."""
        w = body_point_weights(self._host, x_m, y_m)
        return np.concatenate([w, np.zeros(len(self.dof_names) - w.size)])

    def output_specs(self) -> dict[str, OutputSpec]:
        n = len(self.dof_names)
        nh = len(self._host.dof_names)
        pad = n - nh
        specs: dict[str, OutputSpec] = {}
        for name, s in self._host.output_specs().items():
            specs[name] = OutputSpec(name, s.unit, np.concatenate([s.q_w, np.zeros(pad)]),
                                     np.concatenate([s.v_w, np.zeros(pad)]), s.u_w, s.w_w, s.description)
        m = len(self.input_names)
        zn, zm = np.zeros(n), np.zeros(m)
        e = np.eye(n)
        floor = np.concatenate([self._floor(), np.zeros(pad)])
        specs["seat"] = OutputSpec("seat", "m", e[nh], zn, zm, zm, "seat pan (occupant interface)")
        specs["seat_floor"] = OutputSpec("seat_floor", "m", floor, zn, zm, zm, "floor under the seat")
        specs["seat_travel"] = OutputSpec("seat_travel", "m", e[nh] - floor, zn, zm, zm,
                                          "seat suspension extension (seat minus floor)")
        if pad > 1:
            for i, nm in enumerate(_WS_OUT):
                specs[nm] = OutputSpec(nm, "m", e[nh + 1 + i], zn, zm, zm, nm.replace("_", " "))
        return specs

    def kinetic_energy_shares(self, shape: np.ndarray) -> np.ndarray:
        """Share of each coordinate in a mode's kinetic energy, ``Re(φ_i* (M φ)_i) / φᴴMφ``
        (sums to 1; coordinates in :attr:`dof_names` order)."""
        phi = np.asarray(shape, dtype=complex)
        e = (np.conj(phi) * (self.matrices().M @ phi)).real
        tot = e.sum()
        return e / tot if tot > 0 else np.zeros_like(e)

    def label_mode(self, shape: np.ndarray, index: int) -> str:
        """The host's label when the host coordinates carry most of the mode's kinetic
        energy (the seat and occupant then ride along), else ``seat`` when the occupant moves
        with the seat (the seat suspension mode: occupant motion relative to the seat below
        half the seat's motion relative to the floor) or after the seat-side coordinate moving
        most relative to the floor."""
        nh = len(self._host.dof_names)
        if self.kinetic_energy_shares(shape)[:nh].sum() >= 0.5:
            return self._host.label_mode(shape[:nh], index)
        rel_c = shape[nh:] - self._floor() @ shape[:nh]
        if rel_c.size > 1 and np.abs(rel_c[1:] - rel_c[0]).max() < 0.5 * abs(rel_c[0]):
            return "seat"
        rel = np.abs(rel_c)
        k = int(np.argmax(rel))
        return "seat" if k == 0 else f"occupant ({_WS_DOFS[k - 1].removeprefix('z_')})"

    # ------------------------------------------------------------------ seat alone
    def seat_transmissibility(self, frequency_hz: np.ndarray, output: str = "seat") -> np.ndarray:
        """Complex transmissibility from floor motion to ``output`` (``seat`` or an
        ``occupant_*`` output) of the seat and occupant on a floor moved as a given input
        (the host's reaction is not needed: the seat sees only the floor).

        Parameters
        ----------
        frequency_hz
            Frequencies, Hz.
        output
            ``seat`` or ``occupant_pelvis`` / ``occupant_viscera`` / ``occupant_torso`` /
            ``occupant_head``.

        Returns
        -------
        numpy.ndarray
            ``X_out / X_floor`` (dimensionless, equal for displacement and acceleration).
        """
        masses, links = _occupant(self._params)
        ns = len(masses)
        names = ["seat", *(_WS_OUT if ns > 1 else ())]
        if output not in names:
            raise ParameterError("output", f"choose from {', '.join(names)}")
        K = np.zeros((ns, ns))
        C = np.zeros((ns, ns))
        Ku = np.zeros((ns, 1))
        Cu = np.zeros((ns, 1))
        for i, j, k, c in links:
            a = np.zeros(ns)
            a[i] = 1.0
            if j >= 0:
                a[j] -= 1.0
            else:
                Ku[i, 0] += k
                Cu[i, 0] += c
            K += k * np.outer(a, a)
            C += c * np.outer(a, a)
        w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
        from roadvib.vehicle import kernels  # numba: imported where used

        G = kernels.input_receptance(np.diag(masses), C, K, Ku, Cu, w)
        return G[:, names.index(output), 0]
