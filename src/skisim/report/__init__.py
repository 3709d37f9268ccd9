"""Self-contained HTML reports of a study directory or a single run directory.

>>> from skisim.report import write_report
>>> write_report("out/pressure-sweep")          # doctest: +SKIP
PosixPath('out/pressure-sweep/report.html')

One HTML file holds everything a colleague needs: figures embedded as base64 PNG, the result
tables, the config, and the provenance (skisim version, dates, the seeds' references). It loads
nothing from the network: no scripts, no style sheets, no fonts, no links to other files.
"""

from .html import REFERENCES, build_report, write_report

__all__ = ["REFERENCES", "build_report", "write_report"]
