"""``skisim ski CONFIG``: the ski's properties (summary table or JSON) and a figure along it."""

from __future__ import annotations

from . import _common

#: Rows of the printed table: (summary key, label, factor, unit).
_ROWS = (
    ("length_m", "length", 1.0, "m"),
    ("contact_length_m", "contact length", 1.0, "m"),
    ("tail_width_m", "tail width", 1e3, "mm"),
    ("waist_width_m", "waist width", 1e3, "mm"),
    ("shovel_width_m", "shovel width", 1e3, "mm"),
    ("sidecut_radius_m", "sidecut radius", 1.0, "m"),
    ("sidecut_depth_m", "sidecut depth", 1e3, "mm"),
    ("mass_kg", "mass", 1.0, "kg"),
    ("cog_xi_m", "centre of gravity from tail", 1.0, "m"),
    ("EI_waist_Nm2", "EI at the waist", 1.0, "N m^2"),
    ("GJ_waist_Nm2", "GJ at the waist", 1.0, "N m^2"),
    ("EI_min_Nm2", "EI min", 1.0, "N m^2"),
    ("EI_max_Nm2", "EI max", 1.0, "N m^2"),
    ("GJ_min_Nm2", "GJ min", 1.0, "N m^2"),
    ("GJ_max_Nm2", "GJ max", 1.0, "N m^2"),
)


def register(subparsers):
    parser = subparsers.add_parser(
        "ski", help="properties of a ski (summary table, --json) and a figure along it",
        description="Print the ski's summary (length, contact length, widths, sidecut radius, "
                    "mass, CoG, EI/GJ at the waist and their range) and write ski.png (width, "
                    "thickness, EI, GJ and mass along the ski) into --out (default: the current "
                    "directory). With --json only the JSON is written, and ski.png only if --out "
                    "is given. Without CONFIG: the default ski (xt165).")
    _common.add_config_argument(parser, optional=True)
    _common.add_set_option(parser)
    _common.add_json_option(parser)
    _common.add_out_option(parser, help="directory for ski.png (default: the current directory; "
                                        "with --json: no figure unless --out is given)")
    parser.add_argument("--no-plot", action="store_true", help="do not write the figure")
    _common.add_debug_option(parser)
    return parser


def ski_rows(summary: dict) -> list[tuple[str, str]]:
    """Human-readable rows of a ski summary."""
    rows = [("name", summary.get("name", ""))]
    for key, label, factor, unit in _ROWS:
        if key in summary and summary[key] is not None:
            rows.append((label, f"{_common.format_value(summary[key] * factor)} {unit}"))
    if summary.get("provenance"):
        rows.append(("provenance", summary["provenance"]))
    return rows


def describe_ski(cfg: dict, out=None, plot: bool = True, json_output: bool = False):
    """Build the ski of ``cfg``, print its summary and (optionally) write ski.png into ``out``."""
    from skisim import api
    from skisim.construction import ski_summary

    ski = api.build_ski(cfg)
    summary = ski_summary(ski)
    figure = None
    if plot and out is not None:
        from skisim.plots.ski import plot_ski

        figure = plot_ski(ski, _common.out_dir(out) / "ski.png")
    if json_output:
        _common.emit_json(summary)
    else:
        _common.print_table(ski_rows(summary), title="Ski")
        if figure is not None:
            print(f"  figure: {figure}")
    return ski, summary


def run(args) -> int:
    _common.check_out(args)
    cfg = _common.config_from_args(args)
    # a --json run is for scripts: it writes nothing into the current directory unasked
    out = args.out if args.out is not None else (None if args.json else ".")
    describe_ski(cfg, out=out, plot=not args.no_plot, json_output=args.json)
    return 0
