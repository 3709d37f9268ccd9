"""``skisim plot STUDY_DIR``: sensitivity figures of a study (lines for 1-D, heat maps for 2-D)."""

from __future__ import annotations

from pathlib import Path

from . import _common


def register(subparsers):
    parser = subparsers.add_parser(
        "plot", help="figures of a study: each metric against each swept key",
        description="Read STUDY_DIR/study.nc and draw the sensitivity of each metric to each "
                    "swept config key: line plots for a one-dimensional sweep, heat maps (and "
                    "lines per value of the first key) for two dimensions, scatter plots for "
                    "samples and larger grids. PNG files go to STUDY_DIR/figures/ by default.")
    parser.add_argument("study_dir", metavar="STUDY_DIR", help="directory holding study.nc")
    _common.add_out_option(parser, help="directory for the figures (default: STUDY_DIR/figures)")
    parser.add_argument("--metric", dest="metrics", action="append", default=None,
                        metavar="NAME", help="draw only this metric (repeatable)")
    _common.add_json_option(parser)
    _common.add_debug_option(parser)
    return parser


def open_study_dir(path: str | Path):
    """study.nc of a study directory (or the file itself); SpecError if there is none."""
    from skisim.specs import SpecError
    from skisim.studies.results import open_study

    path = Path(path)
    target = path / "study.nc" if path.is_dir() else path
    if not target.is_file():
        raise SpecError("STUDY_DIR", str(path), "holds no study.nc (run skisim study first)")
    return open_study(target, "STUDY_DIR")  # a damaged or foreign file: SpecError


def run(args) -> int:
    from skisim.plots.study import numeric_metrics, plot_study
    from skisim.specs import SpecError

    ds = open_study_dir(args.study_dir)
    if args.metrics:
        known = numeric_metrics(ds)
        unknown = [m for m in args.metrics if m not in known]
        if unknown:
            raise SpecError("--metric", unknown[0],
                            "not a numeric metric of this study; metrics: " + ", ".join(known))
    study_dir = Path(args.study_dir)
    base = study_dir if study_dir.is_dir() else study_dir.parent
    out = _common.out_dir(Path(args.out) if args.out else base / "figures")
    paths = plot_study(ds, out, args.metrics)
    if args.json:
        _common.emit_json({"figures": [str(p) for p in paths]})
    else:
        if not paths:
            print("no numeric metric with a finite value: nothing to draw")
        for path in paths:
            print(f"  wrote {path}")
    return 0
