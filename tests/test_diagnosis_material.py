"""The material and normalisation mistakes of issue 23 (Kd↔Ks swapped, Ka·Ia missing, l or v left
unnormalised, the specular colour from Kd, shininess ignored): each gets its own hint, never another's
(real renders through the worker, against the stored mistake renders of reference/mistakes/)."""

from __future__ import annotations

import pytest

from conftest import COURSE, ROOT, solution
from grader.corpus import load_corpus

CORPUS = ROOT / "tests" / "corpus"
NEW = ("kd_ks_swapped", "ambient_missing", "l_not_normalised", "v_not_normalised", "specular_from_kd",
       "shininess_ignored")
ASSIGNMENTS = ("blinn_phong", "phong", "multi_light")
CASES = [(a, c) for a in ASSIGNMENTS for c in load_corpus(a, CORPUS, COURSE.load(a).files) if c.name in NEW]


def test_every_new_mistake_is_in_every_blinn_phong_like_corpus():
    assert sorted((a, c.name) for a, c in CASES) == sorted((a, n) for a in ASSIGNMENTS for n in NEW)
    for _, case in CASES:
        assert case.hint and not case.correct
    # no two of them share a hint: a shared one could not tell the student which it is
    for a in ASSIGNMENTS:
        texts = [c.hint for x, c in CASES if x == a]
        assert len(set(texts)) == len(texts), a


@pytest.mark.parametrize("assignment,case", CASES, ids=[f"{a}/{c.name}" for a, c in CASES])
def test_each_new_mistake_gets_its_own_hint_and_no_others(grade_folder, assignment, case):
    doc = grade_folder(case.path, assignment)["assignments"][0]
    failed = [s for s in doc["scenes"] if not s["passed"] and not s["hidden"]]
    assert failed, case.name
    named = [s["hint"]["case"] for s in failed if s["hint"]]
    # its own hint in most of the scenes it fails (l_not_normalised looks like directional_not_normalised
    # under a directional light: those scenes get no hint at all), and never another mistake's
    assert named.count(case.name) * 2 >= len(failed), (case.name, [(s["name"], s["hint"]) for s in failed])
    assert set(named) == {case.name}, (case.name, named)
    for s in failed:
        if s["hint"]:
            assert s["hint"]["text"] == case.hint.rstrip(".")


def test_kd_ks_swap_written_another_way_gets_the_material_hint(grade_folder, write_submission):
    """Not the corpus file: the swap made once, at the top, under the student's own names."""
    vert, frag = solution("blinn_phong")
    swapped = frag.replace("void main()\n{\n", "void main()\n{\n    vec4 diffuseColour = Ks, specularColour = Kd;\n")
    swapped = swapped.replace("max(Kd * dot(l, n) * Id, 0.0)", "max(diffuseColour * dot(l, n) * Id, 0.0)")
    swapped = swapped.replace("Ks * Is * pow(", "specularColour * Is * pow(")
    assert swapped.count("Colour") == 4  # declared twice, used twice
    doc = grade_folder(write_submission({"blinn_phong": (vert, swapped)}), "blinn_phong")["assignments"][0]
    hinted = [s for s in doc["scenes"] if s["hint"]]
    assert len(hinted) >= 4, [(s["name"], s["message"]) for s in doc["scenes"]]
    for s in hinted:
        assert s["hint"]["case"] == "kd_ks_swapped"
        assert "Kd and Ks are swapped" in s["message"]
