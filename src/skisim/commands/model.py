"""``skisim model CONFIG --mjcf out.xml``: the MuJoCo model of the configured sledge."""

from __future__ import annotations

from pathlib import Path

from . import _common


def register(subparsers):
    parser = subparsers.add_parser(
        "model", help="write the MuJoCo model (MJCF) of the configured sledge or skier",
        description="Build the seed-001 sledge (segmented skis, hinges with EI/l and GJ/l, "
                    "springref camber) at its start pose and write it as MJCF, to open in "
                    "MuJoCo's viewer (python -m mujoco.viewer --mjcf out.xml). The snow forces "
                    "come from skisim's kernel and are not part of the MJCF.")
    _common.add_config_argument(parser)
    _common.add_set_option(parser)
    parser.add_argument("--mjcf", metavar="FILE", help="write the MJCF here (default: stdout)")
    _common.add_json_option(parser)
    _common.add_debug_option(parser)
    return parser


def run(args) -> int:
    import skisim.io.dynamics_config  # noqa: F401  (registers [scenario] etc. before --set)
    from skisim.dynamics.run import sledge_mjcf
    from skisim.io.atomic import atomic_write_text

    cfg = _common.config_from_args(args, command="model")
    xml = sledge_mjcf(cfg)
    if args.mjcf:
        path = Path(args.mjcf)
        atomic_write_text(path, xml)
        summary = {"mjcf": str(path), "bytes": len(xml)}
        if args.json:
            _common.emit_json(summary)
        else:
            print(f"wrote {path} ({len(xml)} bytes)")
    else:
        print(xml)
    return 0
