"""Reference images: stored lossless PNGs with a manifest, or rendered from the solution on demand.

``reference/images/manifest.json`` records, for every scene, the hash of what decides its
image (the scene's uniforms, mesh, resolution and the reference solution's source) and
the renderer that made it. At grading time a stored image whose hash matches is used as
is; one that is stale (the YAML or the solution changed since ``grader reference build``)
is rendered afresh from the solution, with a warning, and kept in memory for the rest of
the process. A reference is never rendered when a stored one matches.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from .course import MANIFEST
from .course.model import DEFAULT_FILES, Scene
from .images import read_reference_png


class MissingReference(LookupError):
    """No usable reference image for a scene and no solution to render one (a student bundle)."""


class UnusableReference(MissingReference):
    """A reference no scene may be graded against: it shows (almost) nothing, holds NaN/Inf, or
    comes from a solution that leaves part of the declared interface unused."""


# A reference whose object covers less than this is refused: an empty frame would pass a shader
# that draws nothing. The shipped scenes cover 28-56 % of their frames (18,682 to 36,771 of 65,536 pixels);
# 0.5 % is far below any scene worth grading and far above a stray triangle (docs/assignments.md).
MIN_COVERAGE_FRACTION = 0.005
MIN_COVERAGE_PIXELS = 64


def reference_problems(scene: Scene, coverage, nonfinite: int = 0, unused=()) -> list[str]:
    """Why a reference render of ``scene`` must not be used ([] when it may)."""
    problems = []
    covered = int(coverage.sum())
    w, h = scene.resolution
    need = max(MIN_COVERAGE_PIXELS, int(MIN_COVERAGE_FRACTION * w * h))
    if covered < need:
        problems.append(f"the object covers {covered} of {w * h} pixels (at least {need} needed): is the mesh in "
                        f"view, and does the solution's gl_Position use the declared matrices?")
    if nonfinite:
        problems.append(f"{nonfinite} pixels of the solution's render are NaN or Inf")
    if unused:
        problems.append(f"the solution does not use {', '.join(unused)} (declared in the interface): are its names "
                        f"the interface's?")
    return problems


def solution_files(solutions_dir: Path, assignment: str, variant: str | None = None,
                   files: tuple = DEFAULT_FILES) -> tuple[Path, Path]:
    """(vertex, fragment) shader of the model solution, or of an accepted variant: its folder
    ``<assignment>/variants/<variant>/`` holds its fragment shader, and its vertex shader where it differs
    from the model's. ``files``: the assignment's (vertex, fragment) file names (its ``files:``)."""
    vert, frag = files
    model = Path(solutions_dir) / assignment
    if variant is None:
        return model / vert, model / frag
    folder = model / "variants" / variant
    vertex = folder / vert
    return (vertex if vertex.is_file() else model / vert), folder / frag


def solution_hash(solutions_dir: Path, assignment: str, variant: str | None = None,
                  files: tuple = DEFAULT_FILES) -> str:
    """The solution's bytes' hash (its file names are no part of it: a renamed solution keeps its references)."""
    h = hashlib.sha256()
    for path in solution_files(solutions_dir, assignment, variant, files):
        h.update(path.read_bytes())
    return h.hexdigest()


def reference_key(scene: Scene, sol_hash: str) -> str:
    return hashlib.sha256(f"{scene.render_hash}:{sol_hash}".encode()).hexdigest()


def reference_label(scene: Scene, variant: str | None = None) -> str:
    """The manifest's name of a render's reference image (the PNG is this name + .png under reference/images/):
    ``<assignment>/<render label>``, an accepted variant's ``<assignment>/variants/<variant>/<render label>``."""
    if variant is None:
        return f"{scene.assignment}/{scene.label}"
    return f"{scene.assignment}/variants/{variant}/{scene.label}"


def _usable_entry(entry) -> bool:
    return isinstance(entry, dict) and isinstance(entry.get("file"), str) and isinstance(entry.get("key"), str) \
        and not Path(entry["file"]).is_absolute() and ".." not in Path(entry["file"]).parts


def load_manifest(images_dir: Path) -> dict:
    """The manifest, its unusable entries left out (they read as stale); a manifest that cannot be read
    is an empty one, with ``problem`` saying why (every image then reads as stale)."""
    path = Path(images_dir) / MANIFEST
    if not path.is_file():
        return {"images": {}}
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        where = f"{path}:{exc.lineno}" if isinstance(exc, json.JSONDecodeError) else str(path)
        return {"images": {}, "problem": f"{where}: cannot be read ({getattr(exc, 'msg', exc)}): every reference "
                                         f"image reads as stale; run 'grader reference build'"}
    if not isinstance(manifest, dict) or not isinstance(manifest.get("images", {}), dict):
        return {"images": {}, "problem": f"{path}: not a manifest (expected {{\"images\": {{...}}}}): every reference "
                                         f"image reads as stale; run 'grader reference build'"}
    manifest["images"] = {k: v for k, v in manifest.get("images", {}).items() if _usable_entry(v)}
    return manifest


class ReferenceStore:
    """``get(scene, variant=None)`` -> (image, coverage) for the reference of a render: the model
    solution's, or an accepted variant's (:class:`grader.course.model.Variant`)."""

    def __init__(self, images_dir: Path, solutions_dir: Path, render_solution=None, files=None):
        self.images_dir = Path(images_dir)
        self.solutions_dir = Path(solutions_dir)
        # assignment -> its (vertex, fragment) file names (Course.shader_files); the defaults where None
        self.files = files or (lambda assignment: DEFAULT_FILES)
        self.manifest = load_manifest(self.images_dir)
        self.render_solution = render_solution  # callable(scene, variant) -> (image, coverage), for stale entries
        self._cache: dict = {}
        self._stats: dict = {}
        self._solution_hashes: dict = {}
        self.rendered: list[str] = []  # references rendered here because their stored image was stale

    def solution_hash(self, assignment: str, variant: str | None = None) -> str | None:
        """The solution's hash, or None where the solutions are not shipped (a student bundle)."""
        key = (assignment, variant)
        if key not in self._solution_hashes:
            try:
                self._solution_hashes[key] = solution_hash(self.solutions_dir, assignment, variant,
                                                           self.files(assignment))
            except OSError:
                self._solution_hashes[key] = None
        return self._solution_hashes[key]

    def stored_entry(self, scene: Scene, variant: str | None = None) -> dict | None:
        entry = self.manifest.get("images", {}).get(reference_label(scene, variant))
        if not entry:
            return None
        sol = self.solution_hash(scene.assignment, variant)
        if sol is None:  # no solution to hash: the scene itself must be unchanged since the build
            sol = entry.get("solution_hash") if entry.get("scene_hash") == scene.render_hash else None
        if sol is not None and entry.get("key") == reference_key(scene, sol):
            return entry
        return None

    def renders_afresh(self, scene: Scene, variant: str | None = None) -> bool:
        """Whether this store grades the render against the solution rendered now: no current image
        is stored for it (the scene or the solution changed since it was built), and the solution is here."""
        entry = self.stored_entry(scene, variant)
        stored = entry is not None and (self.images_dir / entry["file"]).is_file()
        return not stored and self.render_solution is not None and \
            self.solution_hash(scene.assignment, variant) is not None

    def get(self, scene: Scene, variant: str | None = None):
        key = (scene.assignment, scene.label, variant)
        name = reference_label(scene, variant)
        if key not in self._cache:
            entry = self.stored_entry(scene, variant)
            if entry is not None and (self.images_dir / entry["file"]).is_file():
                image, coverage = read_reference_png(self.images_dir / entry["file"])
                problems = reference_problems(scene, coverage)
                if problems:
                    raise UnusableReference(f"the stored reference image of {name} is unusable: "
                                            f"{'; '.join(problems)}")
                self._cache[key] = image, coverage
            elif self.render_solution is not None and self.solution_hash(scene.assignment, variant) is not None:
                self._cache[key] = self.render_solution(scene, variant)
                self.rendered.append(name)
            elif scene.hidden:
                raise MissingReference("graded by your instructor (a hidden scene: its reference is not shipped)")
            else:
                raise MissingReference(f"no up-to-date reference image for {name} and no "
                                       f"solution to render one: ask your instructor for an updated bundle "
                                       f"('grader reference build', then 'grader export student')")
        return self._cache[key]

    def same_as_model(self, scene: Scene, variant: str) -> bool:
        """Whether the variant's reference of ``scene`` is the model's, pixel for pixel and coverage too
        (checked once per process): most are, where the scene does not show what the variant changes,
        and a comparison with it would repeat the model's to the last bit."""
        key = (scene.assignment, scene.label, variant, "same")
        if key not in self._cache:
            (model, model_cov), (image, coverage) = self.get(scene), self.get(scene, variant)
            self._cache[key] = bool(np.array_equal(model, image) and np.array_equal(model_cov, coverage))
        return self._cache[key]

    def stats(self, scene: Scene, variant: str | None = None):
        """The reference's filtered SSIM moments and gate bounds, computed once per process
        (compare.reference_stats); None above compare.STATS_MAX_PIXELS."""
        key = (scene.assignment, scene.label, variant)
        if key not in self._stats:
            from .compare import reference_stats

            self._stats[key] = reference_stats(self.get(scene, variant)[0], scene.thresholds)
        return self._stats[key]
