"""The paper's report: its cases, its figures and a comparison with every number it states.

The cases are scenarios (:mod:`.cases`); :func:`build_paper_report` writes the report.
"""

from .build import build_paper_report

__all__ = ["build_paper_report"]
