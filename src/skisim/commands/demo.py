"""``skisim demo``: the default ski's properties and seed 000's load case, with figures and files.

Works after a plain ``pip install .``: the seed 000 case is built here in code
(:data:`SEED000_PRESSURE_CONFIG`, the same content as ``examples/seed000_pressure.toml``, which a
test keeps identical).
"""

from __future__ import annotations

from . import _common

#: Seed 000's case in the mixed mode: edge angle 58 deg prescribed, Fz = 2 kN, My = 20 N m, on the
#: default ski (xt165) and the "hard" snow preset. Mx is the model's answer.
SEED000_PRESSURE_CONFIG = {
    "title": "Seed 000: pressure under an edged ski on hard snow (edge angle prescribed)",
    "ski": {"preset": "xt165"},
    "snow": {"preset": "hard"},
    "load": {"Fz": "2 kN", "My": "20 N m", "edge_angle": "58 deg"},
    "solver": {"n_eta": 241},
}


def register(subparsers):
    parser = subparsers.add_parser(
        "demo", help="the default ski and seed 000's pressure case, with figures",
        description="Print the default ski's properties (xt165), solve seed 000's load case "
                    "(edge angle 58 deg, Fz = 2 kN, My = 20 N m on hard snow) and write the "
                    "figures and result files into --out.")
    _common.add_set_option(parser)
    _common.add_json_option(parser)
    _common.add_out_option(parser, default="skisim-demo")
    _common.add_debug_option(parser)
    return parser


def run(args) -> int:
    from skisim.io.config import load_config
    from skisim.io.results import write_json

    from .pressure import solve_and_report
    from .ski import describe_ski

    cfg = load_config(SEED000_PRESSURE_CONFIG, args.overrides, command="pressure")
    out = _common.out_dir(args.out)
    write_json(cfg, out / "config.json")
    if args.json:  # one JSON object with both parts, files written as usual
        from skisim import api
        from skisim.construction import ski_summary
        from skisim.plots.ski import plot_ski

        from .pressure import write_pressure_results

        ski = api.build_ski(cfg)
        plot_ski(ski, out / "ski.png")
        summary, ds = api.run("pressure", cfg)
        write_pressure_results(summary, ds, out)
        _common.emit_json({"ski": ski_summary(ski), "pressure": summary, "out": str(out)})
        return 0
    print("skisim demo: the default ski and seed 000's static load case\n")
    describe_ski(cfg, out=out)
    print()
    print("Seed 000 case: edge angle 58 deg prescribed, Fz = 2 kN, My = 20 N m, hard snow "
          "(the model finds Mx)")
    solve_and_report(cfg, out=out)
    print(f"\nResults and figures in {out}/ (config.json, ski.png, pressure.nc, summary.json, "
          "pressure_map.png, pressure_profiles.png)")
    return 0
