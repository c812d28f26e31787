"""Every error and warning a result carries is a Message, however it got there (no GL needed).

A sentence appended after construction stayed a str while result.py converted only in
__post_init__, and the writers, which read .where and .text, crashed: grader check on a scene
that overran its time limit, for one (the tests that read the result back from its JSON never saw
it). mypy now reports such an append (make test); these keep the two paths it was found on honest.
"""

from __future__ import annotations

import io

from grader.pacing import Attempts, _stubs, assemble
from grader.result import Message, SubmissionResult
from grader.scene import load_assignment
from grader.terminal import error_lines, print_table


def test_a_timed_out_scene_is_a_message_the_table_prints():
    assignment = load_assignment("blinn_phong")
    stubs = _stubs(assignment)
    attempts = Attempts()
    attempts.timed_out[stubs[0].name] = ({"limit_s": 1.0, "reference_s": 0.01}, 2)
    result = assemble(assignment, None, attempts, stubs)
    assert result.errors and all(isinstance(m, Message) for m in result.errors + result.warnings)
    assert [kind for kind, _ in error_lines(result)] == ["error"]
    buf = io.StringIO()
    print_table(SubmissionResult("v", "r", assignments=[result]), buf)  # as grader check does, not read back
    assert buf.getvalue().count("did not finish rendering") == 1


def test_a_submissions_errors_are_messages_and_their_json_is_unchanged():
    doc = {"grader_version": "v", "renderer": "", "python": "", "assignments": [], "errors": ["no folder"]}
    result = SubmissionResult.from_json(doc)
    assert result.errors == [Message.error("no folder")]
    assert result.to_json() == doc
