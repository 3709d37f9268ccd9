"""``skisim turn CONFIG``: the seed-001 sledge's turn at a constant edge angle, or (with
``[scenario] model = "skier"``) the seed-002 skier's sequence of turns."""

from __future__ import annotations

from . import _common

_ROWS = (
    ("status", "status", None, ""),
    ("turn_radius_m", "turn radius (quarter-circle fit)", 1.0, "m"),
    ("turned_deg", "turned within the fit", 1.0, "deg"),
    ("howe_radius_m", "Howe radius r_s cos(theta)", 1.0, "m"),
    ("howe_radius_4mm_m", "Howe radius, 4 mm penetration", 1.0, "m"),
    ("mean_penetration_m", "mean edge penetration", 1e3, "mm"),
    ("howe_radius_penetration_m", "Howe radius at that penetration", 1.0, "m"),
    ("max_penetration_m", "max penetration", 1e3, "mm"),
    ("shear_limited_fraction", "loaded edge at the shear limit", 100.0, "%"),
    ("mean_slip_angle_deg", "mean slip angle", 1.0, "deg"),
    ("inner_lift_off_fraction", "inner ski lifted (time share)", 100.0, "%"),
    ("final_speed_m_s", "final speed", 1.0, "m/s"),
    ("simulated_s", "simulated", 1.0, "s"),
    ("wall_time_s", "wall time", 1.0, "s"),
    ("wall_per_simulated", "wall s per simulated s", 1.0, ""),
)


def register(subparsers):
    parser = subparsers.add_parser(
        "turn", help="simulate the sledge's turn (seed 001) or the skier's turns (seed 002)",
        description="Simulate on MuJoCo with the hypoplastic snow contact: [scenario] model = "
                    "\"sledge\" (default) is seed 001's ski sledge, two segmented skis at a fixed "
                    "edge angle; --out DIR writes turn.nc, summary.json, track.png (Fig. 3), "
                    "forces.png (Fig. 4) and stiffness.png (Fig. 2). model = \"skier\" is seed "
                    "002's skier linking turns; --out writes turn.nc, summary.json, "
                    "trajectory.png (Fig. 5), edge_program.png (Fig. 3), stiffness.png (Fig. 4).")
    _common.add_common_options(parser)
    return parser


def turn_rows(summary: dict) -> list[tuple[str, str]]:
    return _common.summary_rows(summary, _ROWS)


def write_turn_results(summary: dict, ds, out) -> list:
    """turn.nc, summary.json and the three figures into ``out``; returns the paths."""
    from skisim.io.results import write_json, write_netcdf
    from skisim.plots.turn import plot_force_maps, plot_stiffness, plot_track

    out = _common.out_dir(out)
    return [
        write_netcdf(ds, out / "turn.nc"),
        write_json(summary, out / "summary.json"),
        plot_track(ds, summary, out / "track.png"),
        plot_force_maps(ds, out / "forces.png"),
        plot_stiffness(ds, out / "stiffness.png"),
    ]


_SEQUENCE_ROWS = (
    ("status", "status", None, ""),
    ("turn_count", "completed turns", None, ""),
    ("fall_line_distance_m", "distance down the fall line", 1.0, "m"),
    ("speed_start_m_s", "speed at the start", 1.0, "m/s"),
    ("speed_end_m_s", "speed at the end", 1.0, "m/s"),
    ("simulated_s", "simulated", 1.0, "s"),
    ("wall_time_s", "wall time", 1.0, "s"),
)


def sequence_rows(summary: dict) -> list[tuple[str, str]]:
    rows = _common.summary_rows(summary, _SEQUENCE_ROWS)
    lo_hi = summary.get("penetration_range_m")
    if lo_hi:
        rows.append(("edge penetration", f"{lo_hi[0] * 1e3:.1f} - {lo_hi[1] * 1e3:.1f} mm"))
    for i, turn in enumerate(summary.get("turns", []), start=1):
        if turn.get("mean_radius_m") is None:
            continue  # an unfinished last turn has no fitting window
        rows.append((f"turn {i}: mean radius / max deviation",
                     f"{_common.format_value(turn['mean_radius_m'])} m / "
                     f"{_common.format_value(turn['max_deviation_m'] * 100)} cm"))
    return rows


def write_sequence_results(summary: dict, ds, ski, out) -> list:
    """turn.nc, summary.json and seed 002's figures (Figs 5, 3, 4) into ``out``."""
    from skisim.io.results import write_json, write_netcdf
    from skisim.plots import sequence as figures

    out = _common.out_dir(out)
    return [
        write_netcdf(ds, out / "turn.nc"),
        write_json(summary, out / "summary.json"),
        figures.plot_trajectories({"reference": ds}, out / "trajectory.png"),
        figures.plot_edge_program(ds, out / "edge_program.png"),
        figures.plot_stiffness_variants(ski, out / "stiffness.png"),
    ]


def run(args) -> int:
    import json

    import skisim.io.dynamics_config  # noqa: F401  (registers [scenario] etc. before --set)
    from skisim.dynamics.run import run_turn_config

    _common.check_out(args)  # before a long simulation, not after
    cfg = _common.config_from_args(args, command="turn")
    duration = cfg.get("scenario", {}).get("duration", 7.5)
    summary, ds = run_turn_config(cfg, progress=True if duration > 2.0 else None)
    ds.attrs["config"] = json.dumps(cfg, sort_keys=True)
    ds.attrs["command"] = "turn"
    skier = cfg.get("scenario", {}).get("model") == "skier"
    paths = []
    if args.out is not None:
        if skier:
            from skisim.api import build_ski

            paths = write_sequence_results(summary, ds, build_ski(cfg), args.out)
        else:
            paths = write_turn_results(summary, ds, args.out)
    if args.json:
        _common.emit_json(summary)
    elif skier:
        _common.print_table(sequence_rows(summary), title="Skier: sequence of turns (seed 002)")
    else:
        _common.print_table(turn_rows(summary), title="Sledge turn (seed 001)")
        for path in paths:
            print(f"  wrote {path}")
    return 0
