"""The mistake corpus: every known mistake fails, every correct variant passes (real renders, one worker)."""

from __future__ import annotations

import pytest

from conftest import ASSIGNMENTS, ROOT
from grader.corpus import FAMILIES, load_corpus

CORPUS = ROOT / "tests" / "corpus"
CASES = [(a, c) for a in ASSIGNMENTS for c in load_corpus(a, CORPUS)]


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_corpus_is_big_enough(assignment):
    cases = load_corpus(assignment, CORPUS)
    mistakes = [c for c in cases if not c.correct]
    correct = [c for c in cases if c.correct]
    assert len(mistakes) >= 10 and len(correct) >= 4
    assert {c.family for c in mistakes} <= set(FAMILIES)
    # distinct: no two cases share their sources
    assert len({(c.vertex, c.fragment) for c in cases}) == len(cases)


@pytest.mark.parametrize("assignment,case", CASES, ids=[f"{a}/{c.name}" for a, c in CASES])
def test_case_verdict(grade_folder, assignment, case):
    doc = grade_folder(case.path, assignment)["assignments"][0]
    if case.correct:
        assert doc["status"] == "passed", [(s["name"], s["message"]) for s in doc["scenes"] if not s["passed"]]
        assert all(s["passed"] for s in doc["scenes"])
        assert not doc["warnings"], doc["warnings"]
    else:
        # a mistake must build and be caught by the images, not by a compile error
        assert doc["status"] == "failed", (doc["status"], doc["errors"])
        assert any(not s["passed"] for s in doc["scenes"])
        # a hint names this mistake (look-alikes share one) or is absent: never another's (docs/accuracy.md)
        wrong = [(s["name"], s["message"]) for s in doc["scenes"] if not s["passed"] and "Hint: " in s["message"]
                 and not (case.hint and case.hint in s["message"].split("Hint: ", 1)[1])]
        assert not wrong, wrong


def test_a_family_is_any_word_the_shipped_list_a_suggestion(tmp_path):
    """A course's own families (vectors, fog, brdf ...) load; only a non-word is refused, with file and line."""
    from grader.corpus import CorpusError, load_case

    case = tmp_path / "fog_missing"
    case.mkdir()
    (case / "shader.vert").write_text("x")
    (case / "shader.frag").write_text("x")
    for family in ("vectors", "normals", "fog", "brdf", "Tone-map_2"):
        assert family not in FAMILIES or family == "brdf"
        (case / "case.yaml").write_text(f"description: a case\nexpect: fail\nfamily: {family}\n")
        assert load_case(case, "a").family == family
    for bad in ("two words", "'1st'", "[model]"):
        (case / "case.yaml").write_text(f"description: a case\nexpect: fail\nfamily: {bad}\n")
        with pytest.raises(CorpusError, match=r"case.yaml:3: family: expected a word"):
            load_case(case, "a")
