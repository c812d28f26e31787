"""JUnit XML for CI (GitHub Actions, GitLab and Jenkins all show it): one testsuite per
assignment, one testcase per scene.

A scene that rendered but does not match is a ``<failure>``; one that could not be rendered
(compile error, missing file, crash, timeout) is an ``<error>`` carrying the assignment's
errors; a scene this run could not grade (a hidden scene's reference is not in a student
bundle) is ``<skipped>``. The document given is written as is: pass the student view for a
student's CI.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from . import publish
from ..result import Status, SubmissionResult, Ungraded, Verdict


def _clean(text: str) -> str:
    """XML 1.0 cannot hold most control characters; a driver log may contain them."""
    return "".join(c if c in "\t\n\r" or ord(c) >= 0x20 else "?" for c in str(text))


def tree(result: SubmissionResult) -> ET.Element:
    root = ET.Element("testsuites", name="grader")
    totals = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
    seconds_all = 0.0
    if result.errors and not result.assignments:
        suite = ET.SubElement(root, "testsuite", name="submission", tests="1", failures="0", errors="1",
                              skipped="0", time="0")
        case = ET.SubElement(suite, "testcase", classname="submission", name="submission", time="0")
        message = "; ".join(e.text for e in result.errors)
        ET.SubElement(case, "error", message=_clean(message), type=Ungraded.UNUSABLE.value).text = _clean(message)
        totals["tests"] += 1
        totals["errors"] += 1
    for a in result.assignments:
        counts = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
        seconds = float(a.seconds or 0.0)
        seconds_all += seconds
        suite = ET.SubElement(root, "testsuite", name=a.name)
        per_scene = seconds / max(len(a.scenes), 1)
        for s in a.scenes:
            counts["tests"] += 1
            case = ET.SubElement(suite, "testcase", classname=a.name, name=s.name, time=f"{per_scene:.3f}")
            message = _clean(s.message)
            verdict = s.verdict(a.status)
            if verdict in (Verdict.NOT_GRADED, Verdict.PENDING):  # no reference here / graded after the deadline
                ET.SubElement(case, "skipped", message=message)
                counts["skipped"] += 1
            elif verdict is Verdict.PASS:
                pass
            elif a.status is Status.NOT_SUBMITTED:
                words = Status.NOT_SUBMITTED.words
                ET.SubElement(case, "failure", message=words, type=Status.NOT_SUBMITTED.value).text = (
                    f"{words}\npoints 0/{s.max_points:g}")
                counts["failures"] += 1
            elif verdict is Verdict.TIMED_OUT:
                ET.SubElement(case, "error", message=message, type=Verdict.TIMED_OUT.value).text = message
                counts["errors"] += 1
            elif verdict is Verdict.NOT_RENDERED:
                details = "\n".join(_clean(e.text) for e in a.errors) or message
                ET.SubElement(case, "error", message=message, type=a.status.value).text = details
                counts["errors"] += 1
            else:
                ET.SubElement(case, "failure", message=message,
                              type=Verdict.PARTIAL.value if verdict is Verdict.PARTIAL else "mismatch").text = (
                    f"{message}\npoints {s.points:g}/{s.max_points:g}")
                counts["failures"] += 1
            if s.hidden:
                ET.SubElement(ET.SubElement(case, "properties"), "property", name="hidden", value="true")
        for k, v in counts.items():
            suite.set(k, str(v))
            totals[k] += v
        suite.set("time", f"{seconds:.3f}")
        if a.warnings:
            ET.SubElement(suite, "system-out").text = _clean("\n".join(w.text for w in a.warnings))
    for k, v in totals.items():
        root.set(k, str(v))
    root.set("time", f"{seconds_all:.3f}")
    return root


def write(result: SubmissionResult, path: Path) -> None:
    root = tree(result)
    ET.indent(root)
    publish(Path(path), ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n")
