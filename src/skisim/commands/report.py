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


def check_report_target(out) -> None:
    """``--out FILE`` must name a file in a writable folder (SpecError naming --out)."""
    from pathlib import Path

    from skisim.specs import SpecError

    if out is None:
        return
    target = Path(out)
    if target.is_dir():
        raise SpecError("--out", str(out), "is a directory; give the report's file name, e.g. "
                        f"{target / 'report.html'}")
    _common.out_dir(target.parent, "--out")


def run(args) -> int:
    from skisim.report import write_report

    check_report_target(args.out)
    path = write_report(args.directory, args.out)
    if args.json:
        _common.emit_json({"report": str(path), "bytes": path.stat().st_size})
    else:
        print(f"  wrote {path}")
    return 0
