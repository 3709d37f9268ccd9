"""Analysis of simulated turns: circle fits, Howe radii, skidding, lift-off, segmentation."""

from .turn import (
    fit_track_circle,
    howe_radius,
    howe_radius_of_depth_profile,
    lift_off,
    quarter_circle_radius,
    quarter_circle_window,
    slip_angle,
    track_direction,
    turn_segments,
    turn_summary,
    turned_angle,
)

__all__ = ["fit_track_circle", "howe_radius", "howe_radius_of_depth_profile", "lift_off",
           "quarter_circle_radius", "quarter_circle_window", "slip_angle", "track_direction",
           "turn_segments", "turn_summary", "turned_angle"]
