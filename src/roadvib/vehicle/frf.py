"""The :class:`FRF` result object: frequency responses of named outputs at several speeds."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from roadvib.errors import ParameterError
from roadvib.results import concise_repr
from roadvib.vocab import FRFKind

__all__ = ["FRF", "FRFKind"]



@dataclass(frozen=True, eq=False)
class FRF:
    """Frequency response functions of a vehicle to the road profile.

    Attributes
    ----------
    frequency_hz
        Frequencies, Hz, shape ``(f,)``.
    speeds_m_s
        Speeds, m/s, shape ``(V,)``.
    outputs
        Output names, e.g. ``("heave", "pitch")``.
    values
        Complex responses, shape ``(o, V, f)``: per unit road elevation (m) at the first
        axle, the rear inputs delayed by their distance over the speed. For
        ``kind="receptance"`` the output itself (m/m, rad/m, N/m …); for ``"inertance"``
        ``ω² H`` (the paper's eq. 14; magnitude of the acceleration per unit road
        elevation, 1/s² or rad/(m·s²)). The physical acceleration FRF is ``−ω² H``.
    kind
        ``"receptance"`` or ``"inertance"``.
    units
        Unit of each output's FRF.
    vehicle
        Name of the vehicle.
    """

    frequency_hz: np.ndarray
    speeds_m_s: np.ndarray
    outputs: tuple[str, ...]
    values: np.ndarray
    kind: FRFKind
    units: tuple[str, ...]
    vehicle: str = ""

    def __post_init__(self) -> None:
        for name in ("frequency_hz", "speeds_m_s", "values"):
            a = np.array(getattr(self, name), copy=True)
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    @property
    def omega(self) -> np.ndarray:
        """Angular frequencies, rad/s."""
        return 2 * np.pi * self.frequency_hz

    def __getitem__(self, output: str) -> np.ndarray:
        """Complex response of one output, shape ``(V, f)``."""
        try:
            return self.values[self.outputs.index(output)]
        except ValueError:
            raise ParameterError("output", f"no output {output!r} in {self.outputs}") from None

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
