"""The circle fit of the statics' carved radius: :func:`skisim.geometry.fit_circle`, the toolkit's
one least-squares circle (also used by the turn analysis)."""

from ..geometry import fit_circle

__all__ = ["fit_circle"]
