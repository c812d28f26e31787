"""Each scene's "This scene tests" text against what the scene catches (grader/calibrate/claims.py).

The shipped texts are checked against the stored known-mistake renders: calibrate writes one
for every mistake in every scene that mistake fails, so the manifest records what each scene
catches, without rendering anything here. `grader calibrate` runs the same check on fresh
renders (tests/test_calibrate.py).
"""

from __future__ import annotations

import json

import pytest

from conftest import COURSE, ROOT
from grader.calibrate.claims import Claim, check_texts, load_claims, unchecked_texts
from grader.corpus import load_corpus
from grader.course.yamlcheck import SceneError

CLAIMS = ROOT / "tests" / "corpus" / "claims.yaml"


def caught_from_manifest(assignment):
    manifest = json.loads((ROOT / "reference" / "mistakes" / "manifest.json").read_text())
    entries = manifest["assignments"][assignment.name]
    # an animated scene's mistake renders are stored per frame (name@k): it catches a case stored for every frame
    return {s.name: {case for case, e in entries.items() if e.get("kind") != "template"
                     and all(e["scenes"].get(r.label, {}).get("scene_hash") == r.render_hash for r in s.renders)}
            for s in assignment.scenes}


@pytest.mark.parametrize("name", COURSE.names())
def test_every_scene_text_is_true(name):
    a = COURSE.load(name)
    mistakes = {c.name for c in load_corpus(name, COURSE.corpus_dir) if not c.correct}
    true, wrong = check_texts(a, caught_from_manifest(a), mistakes, load_claims(CLAIMS))
    assert wrong == []
    assert len(true) >= 3  # the texts do claim things: the check has something to check


def test_a_false_claim_is_flagged():
    a = COURSE.load("cel")
    claims = [Claim(("floor() against round()",), ("round_bands",)), Claim(("band formula",), ("gouraud",))]
    caught = {s.name: set() for s in a.scenes}
    true, wrong = check_texts(a, caught, {"round_bands"}, claims)
    assert true == []
    problems = {(w["scene"], w["problem"]) for w in wrong}
    assert ("three_bands_point_light",
            "claims 'floor() against round()', but catches none of round_bands") in problems
    assert any("no mistake of the corpus shows it" in p for _, p in problems)  # gouraud: not in the corpus
    caught["three_bands_point_light"] = {"round_bands"}
    true, wrong = check_texts(a, caught, {"round_bands"}, claims[:1])
    assert wrong == [] and true[0]["caught"] == ["round_bands"]


def test_the_old_cel_text_would_be_flagged():
    """The issue's example: three_bands_point_light claimed "l computed per fragment", which no cel mistake shows."""
    a = COURSE.load("cel")
    old = "Three bands under a close point light: shows floor() against round() or ceil(), and l computed per fragment."
    scene = next(s for s in a.scenes if s.name == "three_bands_point_light")
    object.__setattr__(scene, "tests", old)
    mistakes = {c.name for c in load_corpus("cel", COURSE.corpus_dir) if not c.correct}
    _, wrong = check_texts(a, caught_from_manifest(a), mistakes, load_claims(CLAIMS))
    assert [w["claim"] for w in wrong] == ["computed per fragment"]


def test_bad_claims_file_names_file_and_line(tmp_path):
    bad = tmp_path / "claims.yaml"
    bad.write_text("claims:\n  - words: [x]\n    mistakes: []\n")
    with pytest.raises(SceneError, match=r"claims.yaml:\d+: claims\[0\]\.mistakes"):
        load_claims(bad)
    assert load_claims(tmp_path / "absent.yaml") == []


def test_a_text_that_makes_no_claim_is_named_as_unchecked():
    """calibrate must never check nothing silently: a scene whose text no claim's words are in is named."""
    a = COURSE.load("cel")
    claims = [Claim(("band formula",), ("round_bands",))]
    said = [s.name for s in a.scenes if "band formula" in s.tests.lower()]
    assert said and set(unchecked_texts(a, claims)) == {s.name for s in a.scenes if s.tests} - set(said)
    assert unchecked_texts(a, []) == [s.name for s in a.scenes if s.tests]  # no claims file: no text is checked
