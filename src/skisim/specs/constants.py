"""Physical constants and defaults shared by every model (defined once, imported everywhere)."""

from __future__ import annotations

import math

__all__ = ["GRAVITY", "DEFAULT_SLOPE_INCLINATION"]

#: Standard gravity used by every model. [m/s^2]
GRAVITY = 9.81

#: Slope inclination used when a config or scenario gives none (seeds 001 and 002 do not state
#: one; 15 deg is a moderate groomed slope). [rad]
DEFAULT_SLOPE_INCLINATION = math.radians(15.0)
