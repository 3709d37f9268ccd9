"""The discretised beam-on-snow problem of seed 000: residual and Jacobian.

The assembly runs in the compiled loops of :mod:`skisim.statics.kernel` over the tables that
the uniform mesh (:class:`~skisim.statics.mesh.BeamMesh`) precomputes: h and theta at the
quadrature points from the element unknowns, the element vectors from the point forces and the
element Jacobians from the four point coefficients, summed straight into the global residual
and LAPACK band storage.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from ..specs import GRAVITY
from . import kernel
from .mesh import BeamMesh

#: Bounds of a physically meaningful nodal state, used for the residual's round-off floor so that
#: the floor cannot grow with a runaway iterate: |h| [m] (h ~ w tan theta reaches ~5 m at
#: 89.5 deg), |h'| [-], |theta| [rad].
STATE_BOUNDS = (10.0, 1.0, np.pi / 2)


@dataclass(frozen=True)
class PointState:
    """Snow and weight terms at the quadrature points: the rows of
    :data:`skisim.statics.kernel.STATE_ROWS`, one column per point (element-major)."""

    values: np.ndarray  #: (10, n_points)

    h = property(lambda self: self.values[0], doc="base displacement towards the snow [m]")
    theta = property(lambda self: self.values[1], doc="edge angle [rad]")
    cos = property(lambda self: self.values[2], doc="cos(theta) [-]")
    sin = property(lambda self: self.values[3], doc="sin(theta) [-]")
    moments = property(lambda self: (self.values[4], self.values[5], self.values[6]),
                       doc="d1, d2, d3 of the contact strip [m, m^2, m^3]")
    F = property(lambda self: self.values[7], doc="snow line load [N/m]")
    T = property(lambda self: self.values[8], doc="snow torque per length [N m/m]")
    weight_normal = property(lambda self: self.values[9],
                             doc="weight per length normal to the base [N/m]")
    width = property(lambda self: self.values[4], doc="width of the contact strip [m]")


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
        dofs, _, n_theta = mesh.station_shapes([self.x_b])
        self.theta_b_vector = np.zeros(mesh.n_dofs)
        self.theta_b_vector[dofs[0]] += n_theta[0]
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
        self.abs_stiffness_band = np.abs(mesh.stiffness_band)
        self.tables = kernel.Tables(
            mesh.element_stiffness, mesh.shape_h, mesh.shape_theta, mesh.force_h,
            mesh.force_theta, mesh.jacobian_shapes, self.camber, self.half_width,
            self.weight_scale, mesh.stiffness_band)
        self._set_floor_bound()

    def _set_floor_bound(self) -> None:
        #: upper bound of :meth:`residual_floor` over every state (|u| at its bounds) [-]
        self.floor_bound = kernel.scaled_floor(self.abs_stiffness_band, self.state_bounds,
                                               self.state_bounds, self.row_scale)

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
        other._set_floor_bound()
        return other

    def theta_b(self, u) -> float:
        """Edge angle at the binding. [rad]"""
        return float(self.theta_b_vector @ u)

    def point_state(self, u) -> PointState:
        """h, theta, the strip integrals and the weight term at the quadrature points."""
        return self.residual(u, 0.0)[1]

    def residual(self, u, Mx: float) -> tuple[np.ndarray, PointState]:
        """Global residual [N, N m] and the point state it was computed from."""
        R, values = kernel.residual(u, float(Mx), self.k, self.applied, self.f_mx, self.tables)
        return R, PointState(values)

    def jacobian(self, state: PointState) -> np.ndarray:
        """dR/du in LAPACK band storage (2 BAND + 1, n_dofs)."""
        return kernel.jacobian(state.values, self.k, self.tables)

    def residual_floor(self, u) -> float:
        """Round-off floor of the scaled residual: 2.5e-16 |K| |u| with |u| clipped to
        :data:`STATE_BOUNDS`, so a runaway iterate cannot lower the bar it has to pass."""
        return kernel.scaled_floor(self.abs_stiffness_band, u, self.state_bounds,
                                   self.row_scale)
