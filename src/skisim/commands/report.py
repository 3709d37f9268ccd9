"""``skisim report DIR``: one self-contained HTML file for a study or a single run."""

from __future__ import annotations

from . import _common


def register(subparsers):
    parser = subparsers.add_parser(
        "report", help="write a self-contained HTML report of a study or run directory",
        description="Write DIR/report.html (or --out FILE): figures embedded as PNG, result "
                    "tables, the config and the provenance (skisim version, dates, the seeds' "
                    "references). DIR is a study directory (study.nc) or a run directory "
                    "(pressure.nc or turn.nc, e.g. from skisim pressure --out DIR). The file "
                    "loads nothing from the network and can be mailed as it is.")
    parser.add_argument("directory", metavar="DIR", help="study or run directory")
    parser.add_argument("--out", metavar="FILE", default=None,
                        help="report file (default: DIR/report.html)")
    _common.add_json_option(parser)
    _common.add_debug_option(parser)
    return parser


def run(args) -> int:
    from skisim.report import write_report

    path = write_report(args.directory, args.out)
    if args.json:
        _common.emit_json({"report": str(path), "bytes": path.stat().st_size})
    else:
        print(f"  wrote {path}")
    return 0
