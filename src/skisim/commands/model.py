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
    parser.add_argument("--mjcf", metavar="FILE",
                        help="write the MJCF here (default: stdout; with --json, the MJCF is "
                             "the 'mjcf' string of the JSON object)")
    _common.add_json_option(parser)
    _common.add_debug_option(parser)
    return parser


#: Degrees of freedom of each MJCF joint type (a joint without a type is a hinge).
_JOINT_DOFS = {"free": 6, "ball": 3, "hinge": 1, "slide": 1}


def mjcf_counts(xml: str) -> dict:
    """Bodies (without the world), joints and degrees of freedom of an MJCF text."""
    import xml.etree.ElementTree as ElementTree

    root = ElementTree.fromstring(xml)
    joints = [j.get("type", "hinge") for j in root.iter("joint")]
    joints += ["free"] * len(list(root.iter("freejoint")))
    return {"bodies": len(list(root.iter("body"))), "joints": len(joints),
            "dofs": sum(_JOINT_DOFS[kind] for kind in joints)}


def run(args) -> int:
    import skisim.io.dynamics_config  # noqa: F401  (registers [scenario] etc. before --set)
    from skisim import api
    from skisim.io.atomic import atomic_write_text

    cfg = _common.config_from_args(args, command="model")
    xml = api.mjcf(cfg)
    summary = {**mjcf_counts(xml), "bytes": len(xml)}
    if args.mjcf:
        path = Path(args.mjcf)
        atomic_write_text(path, xml)
        if args.json:
            _common.emit_json({"mjcf_path": str(path), **summary})
        else:
            print(f"wrote {path} ({len(xml)} bytes, {summary['bodies']} bodies, "
                  f"{summary['dofs']} degrees of freedom)")
    elif args.json:  # one JSON object on stdout, never raw XML: the MJCF is one of its strings
        _common.emit_json({**summary, "mjcf": xml})
    else:
        print(xml)
    return 0
