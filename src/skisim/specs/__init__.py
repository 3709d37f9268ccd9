"""The vocabulary of skisim: frozen, validated model specifications in SI units."""

from .construction import CamberProfile, Construction, CoreProfile, Layer, Material, PlanForm
from .load import StaticLoad
from .ski import Ski, SpecError, circle_through_three_points
from .snow import Slope, Snow

__all__ = ["CamberProfile", "Construction", "CoreProfile", "Layer", "Material", "PlanForm",
           "Ski", "Snow", "Slope", "StaticLoad", "SpecError", "circle_through_three_points"]
