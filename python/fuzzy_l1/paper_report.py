"""The paper's comparison table and its claims, as data (``metrics.csv``, ``report.md``).

The public home of these names; they live in :mod:`fuzzy_l1._app.paper_report`.
"""

from ._app.paper_report import (
    CSV_COLUMNS,
    GAINS,
    LABELS,
    TRACKING_MAX_E,
    TRACKING_RMS_FACTOR,
    evaluate_claims,
    markdown_table,
    metrics_row,
    read_csv,
    write_csv,
)

__all__ = [
    "GAINS",
    "LABELS",
    "CSV_COLUMNS",
    "TRACKING_RMS_FACTOR",
    "TRACKING_MAX_E",
    "metrics_row",
    "evaluate_claims",
    "write_csv",
    "read_csv",
    "markdown_table",
]
