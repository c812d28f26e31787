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


# --------------------------------------------------------------------------- one vocabulary

def test_the_vocabularies_json_values_are_the_documented_ones():
    from grader.result import ReasonKind, Status, Ungraded, Verdict

    assert [s.value for s in Status] == ["passed", "not_submitted", "failed", "missing", "compile_error", "error",
                                         "timed_out", "crashed"]
    assert [u.value for u in Ungraded] == ["unusable", "not_graded"]
    assert [v.value for v in Verdict] == ["pass", "partial", "fail", "timed_out", "not_rendered", "not_graded",
                                          "pending"]
    assert {k.value for k in ReasonKind} == {"match", "gate", "ssim", "nonfinite", "partial", "frames",
                                             "not_rendered", "not_submitted", "no_reference", "unusable_reference",
                                             "timed_out", "withheld", "message"}
    for v in Verdict:  # every output has its word for every verdict
        assert v.words and v.label and (v.outcome or v is Verdict.NOT_RENDERED)
    assert {s.words for s in Status} | {u.words for u in Ungraded} >= {"grader error", "missing files",
                                                                       "unusable folder", "not graded"}
