"""The built-in full cars, trucks and seated vehicles (factories listed by name in
:data:`roadvib.vehicle.library.BUILTIN_VEHICLES`):

``fullcar_barbosa2012``
    The paper's half car (Barbosa 2012, Table 1, b = 1.0 m, c = 1.4 m) split into left
    and right halves (per-wheel values = half the per-axle ones); track 1.5 m and roll
    inertia 300 kg·m² are illustrative. With identical tracks it reproduces ``barbosa2012``.
``fullcar_sedan``
    Illustrative mid-size saloon (values typical of the class, not a specific car).
``truck_2axle``, ``truck_3axle``, ``truck_3axle_walking_beam``
    Illustrative laden rigid trucks, planar, per-axle values of the order given by Cebon
    (1999, ch. 3 and 5): body bounce 1.2–1.8 Hz, axle hop 8–12 Hz.
``barbosa2012_seat``, ``fullcar_sedan_seat``, ``truck_2axle_seat``
    A seat with the Wan & Schimmels (1995) occupant on those hosts; seat values
    illustrative (car seat cushion about 4 Hz with its occupant; truck suspension seat
    about 1.5 Hz).
"""

from __future__ import annotations

from typing import Any

from roadvib.vehicle.base import VehicleModel
from roadvib.vehicle.full import FullCar, FullCarParams
from roadvib.vehicle.seat import SeatedVehicle, SeatParams
from roadvib.vehicle.truck import (
    ThreeAxleTruck,
    ThreeAxleTruckParams,
    TwoAxleTruck,
    TwoAxleTruckParams,
    WalkingBeamTruck,
    WalkingBeamTruckParams,
)

__all__ = [
    "barbosa2012_seat",
    "fullcar_barbosa2012",
    "fullcar_sedan",
    "fullcar_sedan_seat",
    "truck_2axle",
    "truck_2axle_seat",
    "truck_3axle",
    "truck_3axle_walking_beam",
]


def fullcar_barbosa2012() -> VehicleModel:
    return FullCar(
        FullCarParams(
            body_mass_kg=750.0, pitch_inertia_kg_m2=360.0, roll_inertia_kg_m2=300.0,
            cg_to_front_axle_m=1.0, cg_to_rear_axle_m=1.4, front_track_m=1.5, rear_track_m=1.5,
            front_unsprung_mass_kg=15.0, rear_unsprung_mass_kg=15.0,
            front_suspension_stiffness_n_per_m=9125.0, rear_suspension_stiffness_n_per_m=9125.0,
            front_suspension_damping_n_s_per_m=456.25, rear_suspension_damping_n_s_per_m=456.25,
            front_tyre_stiffness_n_per_m=75000.0, rear_tyre_stiffness_n_per_m=75000.0,
        ),
        name="fullcar_barbosa2012",
        description="Barbosa (2012) Table 1 car split left/right; track and roll inertia illustrative",
    )


def fullcar_sedan() -> VehicleModel:
    return FullCar(
        FullCarParams(
            body_mass_kg=1250.0, pitch_inertia_kg_m2=1800.0, roll_inertia_kg_m2=450.0,
            cg_to_front_axle_m=1.15, cg_to_rear_axle_m=1.55, front_track_m=1.55, rear_track_m=1.53,
            front_unsprung_mass_kg=40.0, rear_unsprung_mass_kg=35.0,
            front_suspension_stiffness_n_per_m=26000.0, rear_suspension_stiffness_n_per_m=22000.0,
            front_suspension_damping_n_s_per_m=1900.0, rear_suspension_damping_n_s_per_m=1700.0,
            front_tyre_stiffness_n_per_m=200000.0, rear_tyre_stiffness_n_per_m=200000.0,
            front_anti_roll_bar_n_m_per_rad=18000.0, rear_anti_roll_bar_n_m_per_rad=6000.0,
        ),
        name="fullcar_sedan",
        description="Illustrative mid-size saloon, 7 DOF, anti-roll bars front and rear",
    )


def truck_2axle() -> VehicleModel:
    return TwoAxleTruck(
        TwoAxleTruckParams(
            body_mass_kg=14000.0, pitch_inertia_kg_m2=60000.0,
            cg_to_front_axle_m=3.0, cg_to_rear_axle_m=2.0,
            front_unsprung_mass_kg=700.0, front_suspension_stiffness_n_per_m=300e3,
            front_suspension_damping_n_s_per_m=20e3, front_tyre_stiffness_n_per_m=1.6e6,
            rear_unsprung_mass_kg=1100.0, rear_suspension_stiffness_n_per_m=800e3,
            rear_suspension_damping_n_s_per_m=30e3, rear_tyre_stiffness_n_per_m=3.2e6,
        ),
        name="truck_2axle",
        description="Illustrative laden 2-axle rigid truck (18 t), planar, per-axle values",
    )


def truck_3axle() -> VehicleModel:
    return ThreeAxleTruck(
        ThreeAxleTruckParams(
            body_mass_kg=21000.0, pitch_inertia_kg_m2=120000.0,
            cg_to_front_axle_m=3.6, cg_to_second_axle_m=2.05, cg_to_third_axle_m=3.4,
            front_unsprung_mass_kg=700.0, front_suspension_stiffness_n_per_m=350e3,
            front_suspension_damping_n_s_per_m=22e3, front_tyre_stiffness_n_per_m=1.6e6,
            second_unsprung_mass_kg=1000.0, second_suspension_stiffness_n_per_m=700e3,
            second_suspension_damping_n_s_per_m=25e3, second_tyre_stiffness_n_per_m=3.2e6,
            third_unsprung_mass_kg=1000.0, third_suspension_stiffness_n_per_m=700e3,
            third_suspension_damping_n_s_per_m=25e3, third_tyre_stiffness_n_per_m=3.2e6,
        ),
        name="truck_3axle",
        description="Illustrative laden 3-axle rigid truck (26 t), independent tandem, planar",
    )


def truck_3axle_walking_beam() -> VehicleModel:
    return WalkingBeamTruck(
        WalkingBeamTruckParams(
            body_mass_kg=21000.0, pitch_inertia_kg_m2=120000.0,
            cg_to_front_axle_m=3.6, cg_to_bogie_pivot_m=2.725, bogie_axle_spread_m=1.35,
            front_unsprung_mass_kg=700.0, front_suspension_stiffness_n_per_m=350e3,
            front_suspension_damping_n_s_per_m=22e3, front_tyre_stiffness_n_per_m=1.6e6,
            bogie_mass_kg=2300.0, bogie_pitch_inertia_kg_m2=1100.0,
            bogie_suspension_stiffness_n_per_m=1.4e6, bogie_suspension_damping_n_s_per_m=50e3,
            bogie_tyre_stiffness_n_per_m=3.2e6,
        ),
        name="truck_3axle_walking_beam",
        description="Illustrative laden 3-axle truck on a walking-beam tandem, planar",
    )


def _seat(host: str, name: str, description: str, **kw: Any) -> VehicleModel:
    return SeatedVehicle(SeatParams(host=host, **kw), name=name, description=description)


def barbosa2012_seat() -> VehicleModel:
    return _seat(
        "barbosa2012", "barbosa2012_seat",
        "barbosa2012 half car with a seat 0.2 m ahead of the CG and the Wan-Schimmels occupant",
        seat_x_from_cg_m=0.2, seat_mass_kg=12.0, seat_stiffness_n_per_m=45000.0, seat_damping_n_s_per_m=700.0)


def fullcar_sedan_seat() -> VehicleModel:
    return _seat(
        "fullcar_sedan", "fullcar_sedan_seat",
        "fullcar_sedan with the driver seat (0.2 m ahead, 0.37 m left of the CG), Wan-Schimmels occupant",
        seat_x_from_cg_m=0.2, seat_y_from_cg_m=0.37, seat_mass_kg=12.0, seat_stiffness_n_per_m=45000.0,
        seat_damping_n_s_per_m=700.0)


def truck_2axle_seat() -> VehicleModel:
    return _seat(
        "truck_2axle", "truck_2axle_seat",
        "truck_2axle with a suspension driver seat above the front axle, Wan-Schimmels occupant",
        seat_x_from_cg_m=2.7, seat_mass_kg=25.0, seat_stiffness_n_per_m=9000.0, seat_damping_n_s_per_m=650.0)
