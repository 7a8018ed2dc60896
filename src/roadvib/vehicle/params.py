"""Bases of the vehicle parameter models (pydantic): one validation policy for every model,
and the axle geometry the half and the full car share."""

from __future__ import annotations

from typing import TYPE_CHECKING, Self

from pydantic import BaseModel, ConfigDict, model_validator

__all__ = ["TwoAxleParams", "VehicleParams"]


class VehicleParams(BaseModel):
    """Base of every vehicle's parameters: frozen, strict types (no strings for numbers),
    no unknown keys, finite numbers only."""

    model_config = ConfigDict(frozen=True, extra="forbid", strict=True, allow_inf_nan=False)


class TwoAxleParams(VehicleParams):
    """Base of the half- and full-car parameters: a body whose centre of gravity is ``b``
    behind the front axle and ``c`` ahead of the rear axle; an optional ``wheelbase_m`` must
    equal ``b + c``.

    Each subclass declares the three geometry fields itself, where they belong in its own
    field order (the order of ``model_dump`` and of the vehicle TOML files).
    """

    if TYPE_CHECKING:
        cg_to_front_axle_m: float
        cg_to_rear_axle_m: float
        wheelbase_m: float | None

    @model_validator(mode="after")
    def _wheelbase(self) -> Self:
        L = self.cg_to_front_axle_m + self.cg_to_rear_axle_m
        if self.wheelbase_m is not None and abs(self.wheelbase_m - L) > 1e-9 * L:
            raise ValueError(
                f"wheelbase_m = {self.wheelbase_m} m but cg_to_front_axle_m + cg_to_rear_axle_m = {L} m"
            )
        return self

    @property
    def L(self) -> float:
        """Wheelbase b + c, m."""
        return self.cg_to_front_axle_m + self.cg_to_rear_axle_m
