"""The export's one refusal: a message for the user, one line, exit status 2 (grader/export/command.py run)."""

from __future__ import annotations


class ExportError(Exception):
    pass
