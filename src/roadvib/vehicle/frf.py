"""The :class:`FRF` result object: frequency responses of named outputs to each road input,
at several speeds."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from roadvib.errors import ParameterError
from roadvib.results import concise_repr
from roadvib.vocab import FRFKind

if TYPE_CHECKING:
    from roadvib.vehicle.base import VehicleModel

__all__ = ["FRF", "FRFKind"]



@dataclass(frozen=True, eq=False)
class FRF:
    """Frequency response functions of a vehicle to the road profile, per road input.

    Like python-control's ``FRD`` (output, input, frequency), the FRF keeps its input
    (wheel) axis: :attr:`receptance` is each output's response to each road input without
    the input's delay; the delays ``e^{−iω x_j/V}`` of the inputs' distances :attr:`input_offsets_m`
    behind the first axle enter at each speed (:attr:`by_input`), and :attr:`values` is the
    sum over the inputs, the response to the road under the first axle. Inputs on different
    wheel tracks (:attr:`input_tracks`) are summed only within their track by
    :attr:`by_track`; :mod:`roadvib.response.power` combines the tracks with the road's
    cross-spectral matrix (docs/method.md §3).

    Attributes
    ----------
    frequency_hz
        Frequencies, Hz, shape ``(f,)``.
    speeds_m_s
        Speeds, m/s, shape ``(V,)``.
    outputs
        Output names, e.g. ``("heave", "pitch")``.
    receptance
        Complex receptance ``Y_j`` of each output to each road input, no delay, shape
        ``(..., o, m, f)`` (leading axes: parameter sets, :mod:`roadvib.vehicle.sweep`); per
        unit road elevation (m) at the input: m/m, rad/m, N/m … (derivative orders applied).
    input_offsets_m
        Distance of each input behind the first axle, m, ``(m,)``.
    input_tracks
        Wheel track of each input (0 left, 1 right; all 0 for planar models), ``(m,)``.
    kind
        ``"receptance"`` or ``"inertance"``: the latter's :attr:`values` and
        :attr:`by_input` are ``ω² H`` (the paper's eq. 14; magnitude of the acceleration
        per unit road elevation, 1/s² or rad/(m·s²)). The physical acceleration FRF is
        ``−ω² H``.
    units
        Unit of each output's FRF.
    vehicle
        Name of the vehicle.
    inputs
        Input names (``("front", "rear")`` …), ``(m,)``.
    """

    frequency_hz: np.ndarray
    speeds_m_s: np.ndarray
    outputs: tuple[str, ...]
    receptance: np.ndarray
    input_offsets_m: np.ndarray = field(repr=False)
    input_tracks: np.ndarray = field(repr=False)
    kind: FRFKind = "receptance"
    units: tuple[str, ...] = ()
    vehicle: str = ""
    inputs: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for name, dtype in (("frequency_hz", float), ("speeds_m_s", float), ("receptance", complex),
                            ("input_offsets_m", float), ("input_tracks", int)):
            # a read-only view of the (large) receptance, a copy of the rest
            a = np.asarray(getattr(self, name), dtype=dtype).view() if name == "receptance" else \
                np.array(getattr(self, name), dtype=dtype, copy=True)
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        o, m, nf = self.receptance.shape[-3:]
        if (o, m, nf) != (len(self.outputs), self.input_offsets_m.size, self.frequency_hz.size) \
                or self.input_tracks.shape != self.input_offsets_m.shape:
            raise ParameterError("receptance", f"shape {self.receptance.shape} does not match {len(self.outputs)} "
                                 f"outputs, {self.input_offsets_m.size} inputs and {self.frequency_hz.size} frequencies")

    @classmethod
    def from_model(cls, model: VehicleModel, frequency_hz: np.ndarray, speeds_m_s: np.ndarray,
                   outputs: Sequence[str], *, kind: FRFKind = "receptance",
                   receptance: np.ndarray | None = None) -> FRF:
        """The FRF of ``model`` on a frequency grid (Hz) at speeds (m/s), unchecked (see
        :meth:`~roadvib.vehicle.base.VehicleModel.frf`); ``receptance`` ``(..., f, o, m)``
        (e.g. of many parameter sets, :func:`roadvib.vehicle.sweep.batch_output_receptance`)
        replaces the model's own :meth:`~roadvib.vehicle.base.VehicleModel.output_receptance`."""
        outputs = tuple(outputs)
        Y = model.output_receptance(frequency_hz, outputs) if receptance is None else receptance
        units = [f"({model.output_unit(o)})/m" for o in outputs]
        if kind == "inertance":
            units = [f"({u})/s²" for u in units]
        return cls(frequency_hz, speeds_m_s, outputs, np.moveaxis(Y, -3, -1), model.input_offsets_m(),
                   model.input_tracks(), kind, tuple(units), model.name, tuple(model.input_names))

    @property
    def omega(self) -> np.ndarray:
        """Angular frequencies, rad/s."""
        return 2 * np.pi * self.frequency_hz

    @property
    def n_tracks(self) -> int:
        """Number of wheel tracks (``max(input_tracks) + 1``)."""
        return int(self.input_tracks.max()) + 1

    @property
    def delays(self) -> np.ndarray:
        """Delay factors ``e^{−iω x_j/V}``, shape ``(V, f, m)``."""
        from roadvib.vehicle import kernels  # numba: imported where used

        return kernels.delay_phases(self.omega, self.input_offsets_m, self.speeds_m_s)

    def _scaled(self, h: np.ndarray) -> np.ndarray:
        return h * self.omega**2 if self.kind == "inertance" else h

    def _delayed_sum(self, sel: np.ndarray | slice) -> np.ndarray:
        """``Σ_{j∈sel} Y_j e^{−iωx_j/V}``, ``(..., o, V, f)`` (receptance, before ``kind``)."""
        Y = np.moveaxis(self.receptance, -1, -3)  # (..., f, o, m)
        return np.einsum("...fom,vfm->...ovf", Y[..., sel], self.delays[:, :, sel])

    @cached_property
    def values(self) -> np.ndarray:
        """Complex response to the road under the first axle, the sum over the inputs with
        their delays, ``H = Σ_j Y_j e^{−iω x_j/V}``, shape ``(..., o, V, f)`` (``ω² H`` for
        ``kind="inertance"``). For a vehicle on two tracks this is the response to the same
        road under both (identical tracks)."""
        a = self._scaled(self._delayed_sum(slice(None)))
        a.setflags(write=False)
        return a

    @property
    def by_input(self) -> np.ndarray:
        """Response to each input with its delay, ``Y_j e^{−iω x_j/V}``, ``(..., o, m, V, f)``
        (times ``ω²`` for ``kind="inertance"``)."""
        ph = np.moveaxis(self.delays, -1, 0)  # (m, V, f)
        return self._scaled(self.receptance[..., :, None, :] * ph)

    @property
    def by_track(self) -> np.ndarray:
        """Response to each wheel track, ``H_a = Σ_{j on a} Y_j e^{−iω x_j/V}``,
        ``(g, ..., o, V, f)`` (times ``ω²`` for ``kind="inertance"``)."""
        return np.stack([self._scaled(self._delayed_sum(self.input_tracks == a)) for a in range(self.n_tracks)])

    def combine(self, combinations: Mapping[str, Mapping[str, float]], *, units: Sequence[str] | None = None) -> FRF:
        """An FRF of linear combinations of the outputs, ``{name: {output: coefficient}}``
        (e.g. a seat axis ``z = heave_acceleration + x · pitch_acceleration``), per input."""
        Y = self.receptance
        parts = []
        for comb in combinations.values():
            h = np.zeros((*Y.shape[:-3], Y.shape[-2], Y.shape[-1]), dtype=complex)
            for o, c in comb.items():
                h += c * Y[..., self._index(o), :, :]
            parts.append(h)
        return self._with(tuple(combinations), np.stack(parts, axis=-3),
                          tuple(units) if units is not None else ("",) * len(parts))

    def select(self, outputs: Sequence[str]) -> FRF:
        """The FRF of some of the outputs."""
        idx = [self._index(o) for o in outputs]
        return self._with(tuple(outputs), self.receptance[..., idx, :, :],
                          tuple(self.units[i] for i in idx) if self.units else ())

    def _with(self, outputs: tuple[str, ...], receptance: np.ndarray, units: tuple[str, ...]) -> FRF:
        return FRF(self.frequency_hz, self.speeds_m_s, outputs, receptance, self.input_offsets_m,
                   self.input_tracks, self.kind, units, self.vehicle, self.inputs)

    def _index(self, output: str) -> int:
        try:
            return self.outputs.index(output)
        except ValueError:
            raise ParameterError("output", f"no output {output!r} in {self.outputs}") from None

    def __getitem__(self, output: str) -> np.ndarray:
        """Complex response of one output, shape ``(V, f)``."""
        return self.values[..., self._index(output), :, :]

    def magnitude(self, output: str) -> np.ndarray:
        """|H| of one output, shape ``(V, f)``."""
        return np.abs(self[output])

    def phase_deg(self, output: str) -> np.ndarray:
        """Phase of one output in degrees, wrapped to (−180, 180], shape ``(V, f)``."""
        return np.degrees(np.angle(self[output]))

    def unit(self, output: str) -> str:
        """Unit of one output's FRF."""
        return self.units[self.outputs.index(output)]

    def to_dict(self, speed_index: int = 0) -> dict[str, Any]:
        """JSON-ready dictionary at one speed (the ``roadvib frf --format json`` layout)."""
        return {
            "vehicle": self.vehicle,
            "kind": self.kind,
            "speed_m_s": float(self.speeds_m_s[speed_index]),
            "frequency_hz": self.frequency_hz.tolist(),
            "outputs": {
                name: {
                    "magnitude": np.abs(self.values[i, speed_index]).tolist(),
                    "phase_deg": np.degrees(np.angle(self.values[i, speed_index])).tolist(),
                    "unit": self.units[i],
                }
                for i, name in enumerate(self.outputs)
            },
        }

    def to_frame(self) -> Any:
        """Long-format :class:`pandas.DataFrame` (speed_m_s, frequency_hz, output, magnitude,
        phase_deg, unit). Needs pandas."""
        import pandas as pd

        rows = []
        for i, name in enumerate(self.outputs):
            for k, v in enumerate(self.speeds_m_s):
                h = self.values[i, k]
                rows.append(
                    pd.DataFrame(
                        {
                            "speed_m_s": v,
                            "frequency_hz": self.frequency_hz,
                            "output": name,
                            "magnitude": np.abs(h),
                            "phase_deg": np.degrees(np.angle(h)),
                            "unit": self.units[i],
                        }
                    )
                )
        return pd.concat(rows, ignore_index=True)

    __repr__ = concise_repr
