"""HTML report of a campaign run, built only from the run folder's files (manifest, tables, parquet, rrd).

``build_report(out_dir)`` writes ``<out_dir>/index.html`` and ``<out_dir>/figures/*.png``. Every link
is relative and every image sits beside the page, so the folder can be moved or zipped as a whole.
"""

from .html import build_report

__all__ = ["build_report"]
