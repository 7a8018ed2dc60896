"""The general linear vehicle core: :class:`VehicleModel`.

A subclass gives only physics: the matrices ``M, C, K`` of its generalised
coordinates, the road-input stiffness and damping matrices ``Ku, Cu``, the position of
each road input behind the first axle and the track it runs on, and its named
outputs. Modal analysis, FRFs at any speed (the delay of each input is its distance
over the speed), the state-space form and the static loads come from here, so quarter
car, half car, full car and trucks differ only in their matrices.

Equation of motion (displacements from static equilibrium, SI units)::

    M q̈ + C q̇ + K q = Ku u + Cu u̇,    u_j(t) = u_track(j)(t − x_j / V)
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from roadvib.errors import ParameterError
from roadvib.limits import check_allocation
from roadvib.results import concise_repr, records_frame
from roadvib.vehicle.frf import FRF, FRFKind

if TYPE_CHECKING:
    from pydantic import BaseModel

__all__ = ["DERIVATIVE_SUFFIXES", "Mode", "OutputSpec", "SystemMatrices", "VehicleModel", "require_vehicle"]

G_ACCEL = 9.80665
"""Standard gravity, m/s² (for static loads)."""

DERIVATIVE_SUFFIXES = {"": 0, "_velocity": 1, "_acceleration": 2}
"""Suffixes that turn a displacement-level output into its first and second time derivative."""


@dataclass(frozen=True, eq=False)
class SystemMatrices:
    """``M, C, K`` (n × n) and road-input matrices ``Ku, Cu`` (n × m), SI units."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    Ku: np.ndarray
    Cu: np.ndarray

    def __iter__(self):  # allows M, C, K, Ku, Cu = matrices
        return iter((self.M, self.C, self.K, self.Ku, self.Cu))


@dataclass(frozen=True, eq=False)
class OutputSpec:
    """A displacement-level output ``y = q_w·q + v_w·q̇ + u_w·u + w_w·u̇``.

    Attributes
    ----------
    name
        Output name (``heave``, ``front_suspension_travel`` …); ``<name>_velocity`` and
        ``<name>_acceleration`` are its derivatives.
    unit
        Unit of ``y`` (m, rad, N, 1).
    q_w, v_w
        Weights on coordinates and their velocities, ``(n,)``.
    u_w, w_w
        Weights on road inputs and their rates, ``(m,)``.
    description
        One line for tables and reports.
    """

    name: str
    unit: str
    q_w: np.ndarray
    v_w: np.ndarray
    u_w: np.ndarray
    w_w: np.ndarray
    description: str = ""


@dataclass(frozen=True)
class Mode:
    """One vibration mode (one eigenvalue of each complex-conjugate pair).

    Attributes
    ----------
    eigenvalue
        State-space eigenvalue λ, 1/s.
    undamped_hz
        ``|λ| / 2π``, Hz (MATLAB ``damp``'s Wn; the paper's Table 3 "damped" column).
    damped_hz
        ``Im λ / 2π``, Hz (0 for an overdamped real mode).
    damping_ratio
        ``−Re λ / |λ|``.
    shape
        Physical mode shape over the coordinates (complex, largest component 1 with zero phase).
    label
        Name of the mode (``bounce``, ``pitch``, ``wheel hop, in phase`` …).
    """

    eigenvalue: complex
    undamped_hz: float
    damped_hz: float
    damping_ratio: float
    shape: np.ndarray = field(repr=False)
    dof_names: tuple[str, ...] = ()
    label: str = ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (``roadvib modes --format json`` layout)."""
        return {
            "undamped_hz": self.undamped_hz,
            "damped_hz": self.damped_hz,
            "damping_ratio": self.damping_ratio,
            "label": self.label,
            "shape": {
                d: {"magnitude": float(abs(c)), "phase_deg": float(np.degrees(np.angle(c)))}
                for d, c in zip(self.dof_names, self.shape, strict=True)
            },
        }

    __repr__ = concise_repr

    def to_frame(self) -> Any:
        """One-row :class:`pandas.DataFrame` (the shape as ``shape_<dof>_magnitude`` and
        ``shape_<dof>_phase_deg`` columns)."""
        d = self.to_dict()
        row = {k: v for k, v in d.items() if k != "shape"}
        for dof, c in d["shape"].items():
            row[f"shape_{dof}_magnitude"] = c["magnitude"]
            row[f"shape_{dof}_phase_deg"] = c["phase_deg"]
        return records_frame([row])


class VehicleModel(ABC):
    """Base of every linear vehicle model.

    Subclasses set :attr:`model_type`, :attr:`dof_names`, :attr:`input_names` and
    implement :meth:`matrices`, :meth:`input_offsets_m`, :meth:`output_specs` and
    :meth:`static_tyre_loads_n`; optionally :meth:`label_mode` and :meth:`input_tracks`.
    Instances are immutable (they hold a frozen parameter object).
    """

    model_type: ClassVar[str]
    dof_names: ClassVar[tuple[str, ...]]
    input_names: ClassVar[tuple[str, ...]]

    def __init__(self, params: BaseModel, *, name: str = "", description: str = "") -> None:
        self._params = params
        self._name = name or self.model_type
        self._description = description
        self._check_stable()

    # ------------------------------------------------------------------ to implement
    @abstractmethod
    def matrices(self) -> SystemMatrices:
        """The system matrices ``M, C, K, Ku, Cu`` in SI units."""

    @abstractmethod
    def input_offsets_m(self) -> np.ndarray:
        """Distance of each road input behind the first axle, m, shape ``(m,)``."""

    @abstractmethod
    def output_specs(self) -> dict[str, OutputSpec]:
        """Displacement-level outputs by name."""

    @abstractmethod
    def static_tyre_loads_n(self) -> np.ndarray:
        """Static vertical load on each road input (tyre), N, shape ``(m,)``."""

    def input_tracks(self) -> np.ndarray:
        """Profile track index each input runs on, shape ``(m,)`` (default: all on track 0)."""
        return np.zeros(len(self.input_names), dtype=int)

    def label_mode(self, shape: np.ndarray, index: int) -> str:
        """Label of a mode from its physical shape (subclasses give physical names)."""
        return f"mode {index + 1} ({self.dof_names[int(np.argmax(np.abs(shape)))]})"

    # ------------------------------------------------------------------ identity
    @property
    def params(self) -> Any:
        """The frozen parameter object."""
        return self._params

    @property
    def name(self) -> str:
        """Vehicle name."""
        return self._name

    @property
    def description(self) -> str:
        """One-line description."""
        return self._description

    def __repr__(self) -> str:
        return f"{type(self).__name__}(name={self._name!r})"

    def with_params(self, **changes: Any) -> VehicleModel:
        """A copy with some parameters changed (validated again)."""
        data = self._params.model_dump()
        unknown = set(changes) - set(data)
        if unknown:
            raise ParameterError(sorted(unknown)[0], f"not a parameter of {self.model_type}")
        data.update(changes)
        return self._from_params(type(self._params)(**data))

    def _from_params(self, params: Any) -> VehicleModel:
        """A model of the same type, name and description with ``params`` (subclasses that
        hold more than their parameters override this)."""
        return type(self)(params, name=self._name, description=self._description)

    def _check_stable(self) -> None:
        M, _, K, _, _ = self.matrices()
        try:
            np.linalg.cholesky(K)
        except np.linalg.LinAlgError:
            raise ParameterError(
                "stiffness",
                f"{self.model_type} {self._name!r}: the stiffness matrix is not positive definite "
                "(a zero stiffness leaves a body free)",
            ) from None
        if np.any(np.linalg.eigvalsh(M) <= 0):
            raise ParameterError("mass", "mass matrix must be positive definite")

    # ------------------------------------------------------------------ outputs
    def output_names(self) -> list[str]:
        """Every selectable output: each displacement-level output and its ``_velocity``
        and ``_acceleration``, plus ``<tyre>_load_ratio`` (dynamic tyre force / static load)."""
        names = []
        for base in self.output_specs():
            names += [base + s for s in DERIVATIVE_SUFFIXES]
        return names

    def output_unit(self, name: str) -> str:
        """SI unit of an output's time signal (not of its FRF)."""
        spec, order = self._resolve(name)
        if order == 0:
            return spec.unit
        per = "s" if order == 1 else "s²"
        return f"{spec.unit}/{per}"

    def _resolve(self, name: str, specs: dict[str, OutputSpec] | None = None) -> tuple[OutputSpec, int]:
        specs = self.output_specs() if specs is None else specs
        if name in specs:
            return specs[name], 0
        for suffix, order in DERIVATIVE_SUFFIXES.items():
            if suffix and name.endswith(suffix) and name[: -len(suffix)] in specs:
                return specs[name[: -len(suffix)]], order
        raise ParameterError(
            "outputs", f"unknown output {name!r} for {self.model_type}; choose from {', '.join(self.output_names())}"
        )

    def output_matrices(self, outputs: Sequence[str]) -> tuple[np.ndarray, ...]:
        """``(Dq, Dv, Du, Dw, orders)`` for the displacement-level part of each output and the
        derivative order (0, 1, 2) to apply on top."""
        specs = self.output_specs()
        resolved = [self._resolve(o, specs) for o in outputs]
        Dq = np.array([s.q_w for s, _ in resolved], dtype=float)
        Dv = np.array([s.v_w for s, _ in resolved], dtype=float)
        Du = np.array([s.u_w for s, _ in resolved], dtype=float)
        Dw = np.array([s.w_w for s, _ in resolved], dtype=float)
        orders = np.array([o for _, o in resolved], dtype=int)
        return Dq, Dv, Du, Dw, orders

    # ------------------------------------------------------------------ modes
    def state_matrix(self) -> np.ndarray:
        """First-order state matrix ``A`` for ``x = [q, q̇]``, shape ``(2n, 2n)``, 1/s."""
        M, C, K, _, _ = self.matrices()
        n = M.shape[0]
        Minv = np.linalg.inv(M)
        return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])

    def modes(self) -> list[Mode]:
        """Modal analysis from the state-space eigenvalues, ordered by undamped frequency.

        Returns one :class:`Mode` per complex-conjugate pair (the one with ``Im λ > 0``)
        and one per real (overdamped) eigenvalue. The shape is the displacement part of
        the eigenvector, scaled so its largest component is 1 with zero phase.
        """
        import scipy.linalg  # here, not at import: a help screen does not need it

        lam, vec = scipy.linalg.eig(self.state_matrix())
        n = len(self.dof_names)
        modes = []
        scale = max(1e-12, float(np.max(np.abs(lam))))
        for i, li in enumerate(lam):
            if li.imag < -1e-9 * scale:
                continue
            shape = vec[:n, i]
            k = int(np.argmax(np.abs(shape)))
            shape = shape / shape[k]
            wn = abs(li)
            modes.append(
                Mode(
                    eigenvalue=complex(li),
                    undamped_hz=float(wn / (2 * np.pi)),
                    damped_hz=float(max(li.imag, 0.0) / (2 * np.pi)),
                    damping_ratio=float(-li.real / wn) if wn > 0 else 1.0,
                    shape=shape,
                    dof_names=tuple(self.dof_names),
                )
            )
        modes.sort(key=lambda m: m.undamped_hz)
        return [
            Mode(m.eigenvalue, m.undamped_hz, m.damped_hz, m.damping_ratio, m.shape, m.dof_names,
                 self.label_mode(m.shape, i))
            for i, m in enumerate(modes)
        ]

    # ------------------------------------------------------------------ state space
    def state_space(self, outputs: Sequence[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """State-space ``(A, B, Cy, Dy)`` with state ``[q, q̇]`` and input ``[u, u̇]`` (2m).

        Outputs of derivative order 0 and 1 are exact; order 2 (acceleration) uses
        ``q̈ = M⁻¹(Ku u + Cu u̇ − K q − C q̇)`` and so needs ``ü`` only when the output
        weights ``u̇`` itself (``w_w ≠ 0``): such outputs raise :class:`ParameterError`.
        """
        M, _C, _K, Ku, Cu = self.matrices()
        n, m = Ku.shape
        A = self.state_matrix()
        Minv = np.linalg.inv(M)
        B = np.block([[np.zeros((n, m)), np.zeros((n, m))], [Minv @ Ku, Minv @ Cu]])
        Dq, Dv, Du, Dw, orders = self.output_matrices(outputs)
        # rows of y = [Dq Dv] x + [Du Dw] [u; u̇] at order 0
        Cx0 = np.hstack([Dq, Dv])
        Du0 = np.hstack([Du, Dw])
        rows_C, rows_D = [], []
        for i, order in enumerate(orders):
            c, d = Cx0[i], Du0[i]
            for _ in range(order):
                if np.any(d[m:] != 0):
                    raise ParameterError("outputs", f"{outputs[i]!r} needs the second derivative of the road")
                c, d = c @ A, c @ B + np.concatenate([np.zeros(m), d[:m]])
            rows_C.append(c)
            rows_D.append(d)
        return A, B, np.array(rows_C), np.array(rows_D)

    # ------------------------------------------------------------------ FRF
    def output_receptance(self, frequency_hz: np.ndarray, outputs: Sequence[str]) -> np.ndarray:
        """Receptance of each output to each road input, without delay, ``(f, o, m)``;
        derivative orders applied (``(iω)^order``)."""
        w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
        M, C, K, Ku, Cu = self.matrices()
        from roadvib.vehicle import kernels  # numba: imported where used

        return kernels.output_receptance(M, C, K, Ku, Cu, w, *self.output_matrices(outputs))

    def frf(
        self,
        frequency_hz: np.ndarray | Sequence[float],
        speeds_m_s: float | Sequence[float] | np.ndarray,
        outputs: Sequence[str] = ("heave", "pitch"),
        *,
        kind: FRFKind = "receptance",
    ) -> FRF:
        """Frequency response to the road profile at one or more speeds.

        Parameters
        ----------
        frequency_hz
            Frequencies, Hz (> 0).
        speeds_m_s
            Speed(s), m/s (> 0). Input ``j`` sees the road delayed by ``x_j / V``.
        outputs
            Output names (see :meth:`output_names`).
        kind
            ``"receptance"`` (H, output per unit road elevation) or ``"inertance"``
            (ω²H, the paper's eq. 14).

        Returns
        -------
        FRF
            With the receptance to each input ``(o, m, f)`` and ``values`` (the sum over the
            inputs with their delays) of shape ``(o, V, f)``.

        Notes
        -----
        ``H(iω, V) = Y(iω) [e^{−iω x_1/V}, …]ᵀ`` with ``Y = D (K − ω²M + iωC)⁻¹ (Ku + iωCu)``
        (Barbosa 2012, eqs. 11–14, corrected in ``docs/method.md`` §2). Inputs on different
        tracks (full car) combine through the road's cross-spectrum:
        :mod:`roadvib.response.power`.
        """
        f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
        v = np.atleast_1d(np.asarray(speeds_m_s, dtype=float))
        if np.any(f <= 0) or not np.all(np.isfinite(f)):
            raise ParameterError("frequency_hz", "frequencies must be finite and > 0 Hz")
        if np.any(v <= 0) or not np.all(np.isfinite(v)):
            raise ParameterError("speed", "speeds must be finite and > 0 m/s")
        if kind not in ("receptance", "inertance"):
            raise ParameterError("kind", f"unknown FRF kind {kind!r} (receptance, inertance)")
        outputs = tuple(outputs)
        n_dof, n_in = len(self.dof_names), len(self.input_names)
        check_allocation(f.size, 16.0 * (v.size * (len(outputs) + n_in) * 2 + len(outputs) * n_in
                                         + 3 * n_dof**2),
                         parameter="frequency_hz (CLI --points)", what="frequency points",
                         hint=f"with {v.size} speed(s), fewer frequencies")
        return FRF.from_model(self, f, v, outputs, kind=kind)


def require_vehicle(vehicle: object) -> VehicleModel:
    """``vehicle`` itself if it is a :class:`VehicleModel` (the check of every compute function).

    Raises
    ------
    ParameterError
        ``vehicle`` is something else, e.g. a name: names and TOML files are read by
        :func:`roadvib.vehicle.load_vehicle`, in the CLI and :func:`roadvib.analyze`.
    """
    if not isinstance(vehicle, VehicleModel):
        raise ParameterError("vehicle", "expected a VehicleModel (use roadvib.load_vehicle(name) to get one), "
                             f"got {type(vehicle).__name__}")
    return vehicle
