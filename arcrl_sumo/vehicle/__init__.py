"""The ego vehicle: single-track dynamics with combined-slip tyres (no SUMO import)."""

from arcrl_sumo.vehicle.model import VehicleAction, VehicleModel, VehicleState, advance
from arcrl_sumo.vehicle.params import GRAVITY, TyreParams, VehicleParams

__all__ = [
    "GRAVITY",
    "TyreParams",
    "VehicleAction",
    "VehicleModel",
    "VehicleParams",
    "VehicleState",
    "advance",
]
