"""The discretised beam-on-snow problem of seed 000: residual and Jacobian.

The assembly is a handful of sparse products with maps precomputed on the mesh
(:class:`~skisim.statics.mesh.BeamMesh`): h and theta at the quadrature points, the element
vectors scattered into the global residual, and the four point coefficients of the Jacobian
scattered into LAPACK band storage. No Python loop over elements, no ``np.add.at``.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from ..specs import GRAVITY
from .foundation import strip_integrals
from .mesh import BAND, BeamMesh

#: Bounds of a physically meaningful nodal state, used for the residual's round-off floor so that
#: the floor cannot grow with a runaway iterate: |h| [m] (h ~ w tan theta reaches ~5 m at
#: 89.5 deg), |h'| [-], |theta| [rad].
STATE_BOUNDS = (10.0, 1.0, np.pi / 2)


@dataclass(frozen=True)
class PointState:
    """Snow and weight terms at the quadrature points (flattened, one entry per point)."""

    h: np.ndarray  #: base displacement towards the snow [m]
    theta: np.ndarray  #: edge angle [rad]
    strip: dict  #: :func:`~skisim.statics.foundation.strip_integrals` at the points
    weight_normal: np.ndarray  #: weight per length normal to the base [N/m]


class StaticProblem:
    """Residual R(u, Mx) = K u + f_snow(u) - f_weight(u) - Fz f_Fz - My f_My - Mx f_Mx.

    Parameters
    ----------
    mesh : BeamMesh
        Mesh of the ski.
    k : float
        Foundation stiffness. [N/m^3]
    Fz : float
        Normal force at the binding. [N]
    My : float
        Pitching moment at the binding. [N m]
    binding_xi : float
        Station of the centre of the load. [m]
    plate_length : float
        Length over which the load is spread (0: point load). [m]
    """

    def __init__(self, mesh: BeamMesh, k: float, Fz: float, My: float, binding_xi: float,
                 plate_length: float):
        self.mesh = mesh
        self.k = float(k)
        self.Fz = float(Fz)
        self.My = float(My)
        self.x_b = float(binding_xi)
        self.plate_length = float(plate_length)
        self.f_fz, self.f_my, self.f_mx = mesh.load_vectors(self.x_b, self.plate_length)
        dofs, _, _, nth = mesh.shape_at(self.x_b)
        self.theta_b_vector = np.zeros(mesh.n_dofs)
        self.theta_b_vector[dofs] += nth
        self.point_weight = mesh.weight.ravel()
        self.camber = mesh.camber.ravel()
        self.half_width = mesh.half_width.ravel()
        self.weight_scale = GRAVITY * mesh.mass_per_length.ravel()
        self.weight = float(np.sum(self.point_weight * self.weight_scale))
        self._set_load(self.Fz, self.My)
        bounds = np.empty(mesh.n_dofs)
        for i, bound in enumerate(STATE_BOUNDS):
            bounds[i::3] = bound
        self.state_bounds = bounds
        self.abs_stiffness = np.abs(mesh.stiffness_dense)

    def _set_load(self, Fz: float, My: float) -> None:
        self.newton_iterations = 0  # all Newton iterations spent on this problem (diagnostics)
        self.Fz, self.My = float(Fz), float(My)
        self.applied = self.Fz * self.f_fz + self.My * self.f_my
        self.force_ref = max(abs(self.Fz) + self.weight, 1.0)
        scale = np.full(self.mesh.n_dofs, 1.0 / (self.force_ref * 0.05))
        scale[0::3] = 1.0 / self.force_ref
        self.row_scale = scale

    def with_load(self, Fz: float, My: float) -> StaticProblem:
        """The same ski, snow and binding under another Fz [N] and My [N m] (shares the mesh
        and the load vectors: the batch path)."""
        other = copy.copy(self)
        other._set_load(Fz, My)
        return other

    def theta_b(self, u) -> float:
        """Edge angle at the binding. [rad]"""
        return float(self.theta_b_vector @ u)

    def point_state(self, u) -> PointState:
        """h, theta, the strip integrals and the weight term at the quadrature points."""
        m = self.mesh
        h = m.point_h @ u
        theta = m.point_theta @ u
        cos = np.cos(theta)
        strip = strip_integrals((h - self.camber) * cos, np.sin(theta), self.half_width, self.k)
        return PointState(h, theta, strip, self.weight_scale * cos)

    def residual(self, u, Mx: float) -> tuple[np.ndarray, PointState]:
        """Global residual [N, N m] and the point state it was computed from."""
        m = self.mesh
        state = self.point_state(u)
        s, pw = state.strip, self.point_weight
        R = (m.stiffness_dense @ u + m.point_h_T @ (pw * (s["F"] - state.weight_normal))
             - m.point_theta_T @ (pw * s["T"]) - self.applied - Mx * self.f_mx)
        return R, state

    def jacobian(self, state: PointState) -> np.ndarray:
        """dR/du in LAPACK band storage (2 BAND + 1, n_dofs)."""
        s, pw = state.strip, self.point_weight
        cos, sin = np.cos(state.theta), np.sin(state.theta)
        da_dtheta = -(state.h - self.camber) * sin
        coefficients = np.concatenate([
            pw * s["dF_da"] * cos,
            pw * (s["dF_da"] * da_dtheta + s["dF_db"] * cos + self.weight_scale * sin),
            -pw * s["dT_da"] * cos,
            -pw * (s["dT_da"] * da_dtheta + s["dT_db"] * cos),
        ])
        m = self.mesh
        snow = (m.band_scatter @ coefficients).reshape(2 * BAND + 1, m.n_dofs)
        return m.stiffness_band + snow

    def residual_floor(self, u) -> float:
        """Round-off floor of the scaled residual: 2.5e-16 |K| |u| with |u| clipped to
        :data:`STATE_BOUNDS`, so a runaway iterate cannot lower the bar it has to pass."""
        clipped = np.minimum(np.abs(u), self.state_bounds)
        return 2.5e-16 * float(np.max((self.abs_stiffness @ clipped) * self.row_scale))

    def scaled_norm(self, R, u, theta_target: float | None) -> float:
        """Euclidean norm of the scaled residual (plus the edge-angle constraint)."""
        r = R * self.row_scale
        value = float(r @ r)
        if theta_target is not None:
            value += (self.theta_b(u) - theta_target) ** 2
        return value ** 0.5
