"""The HTML report a student opens after ``grader check PATH --report DIR`` (docs/report.md).

``DIR/index.html`` plus PNGs beside it: per assignment the verdict, points and errors
(compile errors on the student's own numbered lines); per scene the student's render,
the reference, a difference heat map and the pixels the tolerance gate rejected, with
SSIM, the rejected fraction and their thresholds. Hidden scenes show only name and
outcome. One self-contained folder: no network, no JavaScript.

Layout: :mod:`.panels` (pictures, numpy), :mod:`.page` (HTML, pure), :mod:`.write` (the edge).
"""

from .write import INDEX, PanelStore, ReportError, write_report

__all__ = ["INDEX", "PanelStore", "ReportError", "write_report"]
