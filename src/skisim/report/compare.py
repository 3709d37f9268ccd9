"""The self-contained HTML report of ``skisim compare``: tables of the compared numbers and
their differences from the reference design, and the figures inlined as base64 PNG."""

from __future__ import annotations

import datetime as _dt
from pathlib import Path

from .html import REFERENCES, _esc, _figure, _grid_table, _kv_table, _page

__all__ = ["compare_report"]


def _number(value, factor: float) -> str:
    if value is None:
        return "-"
    return f"{value * factor:.5g}"


def compare_report(differences: dict, figures, notes=()) -> str:
    """The HTML page.

    Parameters
    ----------
    differences : dict
        :func:`skisim.workbench.compare.compare_numbers` output, its metrics' ``factor`` and
        ``display_unit`` optional (default 1 and ``unit``).
    figures : list of (path, caption)
        PNG files to inline.
    notes : iterable of str
        Lines of the "How these numbers were made" section.
    """
    from skisim import __version__

    names = differences["designs"]
    header = ["quantity", "unit", *names, *[f"{n} - {names[0]} [%]" for n in names[1:]]]
    rows = []
    for metric in differences["metrics"].values():
        factor = metric.get("factor", 1.0)
        rel = [("-" if r is None else f"{100 * r:+.2f}")
               for r in metric["relative_difference"][1:]]
        rows.append([metric["label"], metric.get("display_unit", metric["unit"]),
                     *[_number(v, factor) for v in metric["values"]], *rel])
    sections = [
        "<h2>Numbers</h2>",
        f"<p>Reference design: <b>{_esc(names[0])}</b>; the last columns are the relative "
        "differences from it.</p>",
        _grid_table(header, rows),
        "<h2>Figures</h2>",
        *[_figure(Path(path), caption) for path, caption in figures],
        "<h2>How these numbers were made</h2>",
        "<ul>" + "".join(f"<li>{_esc(n)}</li>" for n in notes) + "</ul>",
        _kv_table([("skisim version", __version__),
                   ("written", _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"))]),
        f"<p>Static model: {_esc(REFERENCES['seed000'])}</p>",
    ]
    return _page("skisim compare: " + " vs ".join(names), sections)
