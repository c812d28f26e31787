"""Are the scenes' "This scene tests" texts true? Each claim checked against what the scene catches.

A scene's ``tests`` text is what a failing student reads first, so it must name what that
scene really catches. ``<corpus>/claims.yaml`` lists the claims a text may make (found by
their words) and the corpus mistakes behind each; a claim is true in a scene when at least
one of those mistakes fails it (pure: the caller says what each scene caught, from
``grader calibrate``'s renders or from the stored mistake renders' manifest). A text that makes no
claim the file lists is not checked at all: :func:`unchecked_texts` names those scenes, so calibrate
can say so (docs/assignments.md, "Scene texts: claims.yaml").
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..course.yamlcheck import Checker, Map, SceneError, load_yaml, text

CLAIMS_FILE = "claims.yaml"


@dataclass(frozen=True)
class Claim:
    words: tuple  # any of them in a text makes the claim (lower case)
    mistakes: tuple  # corpus case names that show it


def load_claims(path: Path) -> list[Claim]:
    """The claims file; [] when absent. SceneError (file:line) when it cannot be read."""
    path = Path(path)
    if not path.is_file():
        return []
    doc = load_yaml(path)
    c = Checker(path)
    if not isinstance(doc, dict) or not isinstance(doc.get("claims"), list):
        raise SceneError(f"{path}:1: expected 'claims:' and a list")
    c.no_unknown(doc, {"claims"}, "")
    out = []
    for i, raw in enumerate(doc["claims"]):
        where = f"claims[{i}]"
        if not isinstance(raw, Map):  # the loader builds every mapping as a Map
            raise SceneError(f"{path}:{c.line_of(doc, 'claims')}: {where}: expected a mapping")
        c.no_unknown(raw, {"words", "mistakes"}, where)
        words, mistakes = raw.get("words", []), raw.get("mistakes", [])
        for key, value in (("words", words), ("mistakes", mistakes)):
            if not isinstance(value, list) or not value:
                c.fail(f"{where}.{key}", getattr(raw, "line", 0), "expected a non-empty list")
        out.append(Claim(tuple(text(c, w, f"{where}.words", raw.line).lower() for w in words),
                         tuple(text(c, m, f"{where}.mistakes", raw.line) for m in mistakes)))
    return out


def check_texts(assignment, caught: dict, mistakes: set, claims: list[Claim]) -> tuple[list, list]:
    """(true claims, mismatches), each a list of {"scene", "claim", "mistakes", ...}.

    ``caught[scene name]``: the mistakes that fail that scene; ``mistakes``: every mistake of
    the assignment's corpus. A mismatch's ``problem`` says what is wrong in words."""
    true, wrong = [], []
    for scene in assignment.scenes:
        said = scene.tests.lower()
        for claim in claims:
            word = next((w for w in claim.words if w in said), None)
            if word is None:
                continue
            backing = [m for m in claim.mistakes if m in mistakes]
            hit = sorted(set(backing) & set(caught.get(scene.name, ())))
            entry = {"scene": scene.name, "claim": word, "mistakes": backing or list(claim.mistakes)}
            if not backing:
                wrong.append(dict(entry, problem=f"claims '{word}', but no mistake of the corpus shows it "
                                                 f"({', '.join(claim.mistakes)} are absent)"))
            elif not hit:
                wrong.append(dict(entry, problem=f"claims '{word}', but catches none of {', '.join(backing)}"))
            else:
                true.append(dict(entry, caught=hit))
    return true, wrong


def unchecked_texts(assignment, claims: list[Claim]) -> list[str]:
    """The scenes of ``assignment`` with a ``tests`` text in which no claim of ``claims`` is found: nothing
    that text says is checked (every scene with a text, when there are no claims)."""
    return [s.name for s in assignment.scenes
            if s.tests and not any(w in s.tests.lower() for claim in claims for w in claim.words)]
