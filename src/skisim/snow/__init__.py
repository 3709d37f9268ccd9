"""Pure snow force laws (seeds 001, 002): penetration, unloading, shear, friction, drag."""

from .laws import (
    UNLOADING_NONE,
    UNLOADING_SEED001,
    UNLOADING_SEED002,
    air_drag,
    displaced_volume,
    friction_coefficient,
    penetrated_cross_section,
    penetration_force,
    shear_force_magnitude,
    shear_ramp,
    unloading_factor,
    wedge_penetration,
)

__all__ = [
    "UNLOADING_NONE", "UNLOADING_SEED001", "UNLOADING_SEED002", "air_drag", "displaced_volume",
    "friction_coefficient", "penetrated_cross_section", "penetration_force",
    "shear_force_magnitude", "shear_ramp", "unloading_factor", "wedge_penetration",
]
