"""Vectorised evaluation over parameter sets × frequencies × speeds.

For design-space maps (tuning) and sensitivity studies: the receptances of many
variants of one model are solved in one batched call, and any number of speeds is
then a few matrix products (:class:`~roadvib.vehicle.frf.FRF` with leading parameter-set
axes and :func:`roadvib.response.power.band_rms`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from roadvib.errors import ParameterError
from roadvib.vehicle import kernels
from roadvib.vehicle.base import VehicleModel

__all__ = ["batch_output_receptance", "stack_matrices"]


def stack_matrices(models: Sequence[VehicleModel]) -> tuple[np.ndarray, ...]:
    """Stack ``M, C, K, Ku, Cu`` of models of one type: arrays ``(P, n, n)`` and ``(P, n, m)``."""
    if not models:
        raise ParameterError("models", "need at least one model")
    kinds = {type(m) for m in models}
    if len(kinds) != 1:
        raise ParameterError("models", f"all models must be of one type, got {sorted(k.__name__ for k in kinds)}")
    mats = [tuple(m.matrices()) for m in models]
    return tuple(np.stack([mm[i] for mm in mats]) for i in range(5))


def batch_output_receptance(
    models: Sequence[VehicleModel], frequency_hz: np.ndarray, outputs: Sequence[str]
) -> np.ndarray:
    """Output receptances of every model to each road input, no delay, ``(P, f, o, m)``.

    Derivative orders of the outputs (``_velocity``, ``_acceleration``) are applied as
    ``(iω)^order``. Output weights are taken from each model (they may depend on
    parameters, e.g. tyre stiffness in a tyre force).
    """
    f = np.asarray(frequency_hz, dtype=float)
    w = 2 * np.pi * f
    M, C, K, Ku, Cu = stack_matrices(models)
    per = [m.output_matrices(outputs) for m in models]
    Dq, Dv, Du, Dw = (np.stack([p[i] for p in per]) for i in range(4))
    return kernels.output_receptance(M, C, K, Ku, Cu, w, Dq, Dv, Du, Dw, per[0][4])
