"""The vocabulary of skisim: frozen, validated model specifications in SI units."""

from .constants import DEFAULT_SLOPE_INCLINATION, GRAVITY
from .construction import CamberProfile, Construction, CoreProfile, Layer, Material, PlanForm
from .dynamics import ContactSettings, DynamicsSolver, Sledge, TurnScenario
from .load import DEFAULT_LOAD_READING, LOAD_READINGS, LoadReading, StaticLoad
from .ski import Ski, SpecError, circle_through_three_points
from .snow import Slope, Snow

__all__ = [
    "DEFAULT_LOAD_READING", "DEFAULT_SLOPE_INCLINATION", "GRAVITY", "LOAD_READINGS",
    "CamberProfile", "Construction", "ContactSettings", "CoreProfile", "DynamicsSolver", "Layer",
    "LoadReading", "Material", "PlanForm", "Ski", "Sledge", "Snow", "Slope", "SpecError",
    "StaticLoad", "TurnScenario", "circle_through_three_points",
]
