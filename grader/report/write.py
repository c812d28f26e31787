"""The report's edge: read what the page needs (thresholds, the student's files again), write the folder.

Every file is written atomically (:mod:`grader.atomic`) and ``index.html`` last, so a
browser, or a rerun after a kill, sees either the old page or the new one with all its
images in place. PNGs of an earlier report that the new page no longer shows (a scene
that became hidden, an assignment no longer submitted) are removed afterwards.
"""

from __future__ import annotations

import re
from pathlib import Path, PurePosixPath

from ..atomic import write_text
from ..course import Course
from ..images import write_png
from ..result import SubmissionResult
from ..submission import SHADER_FILES, read_shader
from .page import build_page
from .panels import scene_panels

INDEX = "index.html"
KINDS = ("student", "reference", "difference", "gate")
_OURS = re.compile(r"^[A-Za-z0-9_-]+\.[A-Za-z0-9_-]+\.(?:%s|frame)\.png$" % "|".join(KINDS))


class ReportError(Exception):
    """The report folder cannot be written (the message names the folder and why)."""


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]", "_", name) or "_"


def _scenes(name: str, course: Course) -> dict:
    """scene name -> its grader.course.model.Scene (thresholds, textures); empty when the YAML cannot be loaded."""
    try:
        assignment = course.load(name)
    except Exception:  # an unknown or broken assignment still gets its report, without thresholds
        return {}
    return {s.name: s for s in assignment.scenes}


def _files(name: str, course: Course) -> tuple:
    """An assignment's two file names; the default ones when its YAML cannot be loaded."""
    try:
        return course.shader_files(name)
    except Exception:  # as _scenes: a broken assignment still gets its report
        return SHADER_FILES


def read_student_lines(root: Path, file: str, names=SHADER_FILES):
    """The lines of a student's shader named as the diagnostics name it (relative to the submission),
    read again without following links; or a sentence saying why not. ``names``: the file names a
    submission's shaders have (the graded assignments' files:)."""
    rel = PurePosixPath(file)
    if rel.is_absolute() or ".." in rel.parts or rel.name not in names:
        return f"{file}: not a submission file"
    label = "".join(f"{p}/" for p in rel.parts[:-1])
    data, problem = read_shader(Path(root).joinpath(*rel.parts[:-1]), rel.name, label)
    if data is None:
        return problem
    # the same normalisation as grader.glsl.prepare_source, so the line numbers are the diagnostics'
    text = data.decode("utf-8", errors="replace").replace("\r\n", "\n").replace("\r", "\n")
    return text.split("\n")


def write_report(directory, result: SubmissionResult, course: Course, images: dict | None = None, submission=None,
                 reuse=frozenset()) -> Path:
    """Write ``directory/index.html`` and its PNGs; return the index's path. Raises ReportError.

    ``course``: what the result was graded against (the scenes' thresholds and textures shown).
    ``images``: assignment -> render label (a scene, or ``scene@k`` for frame k) -> SceneImages.
    ``reuse``: assignments whose images are those of the last write to this folder (grader watch
    re-grades one assignment per save): their PNGs already on disk are kept, not encoded again."""
    from ..images import to_u8

    directory = Path(directory)
    images = images or {}
    try:
        if directory.exists() and not directory.is_dir():
            raise ReportError(f"{directory}: exists and is not a folder")
        directory.mkdir(parents=True, exist_ok=True)
        scene_info, written = {}, set()
        for a in result.assignments:
            scenes = _scenes(a.name, course)
            kept_all = images.get(a.name, {})
            for s in a.scenes:
                info = {}
                declared = scenes.get(s.name)
                if declared is not None:
                    info["thresholds"], info["partial"] = declared.thresholds, declared.partial
                    if declared.textures and not s.hidden:
                        info["textures"] = [(n, t.describe()) for n, t in declared.textures]
                label = s.name
                if s.frames:  # the panels show the frame furthest from the reference; a strip shows them all
                    worst = max(s.frames, key=lambda f: f.failing_fraction or 0.0)
                    label, info["frame"] = f"{s.name}@{worst.index}", worst.index
                    if not s.hidden:
                        info["frames"] = {}
                        for f in s.frames:
                            frame_images = kept_all.get(f"{s.name}@{f.index}")
                            if frame_images is None:
                                continue
                            name = f"{_safe(a.name)}.{_safe(s.name)}_{f.index}.frame.png"
                            if a.name not in reuse or not (directory / name).is_file():
                                write_png(directory / name, to_u8(frame_images.image))
                            info["frames"][f.index] = name
                            written.add(name)
                kept = kept_all.get(label)
                if kept is not None and not s.hidden:  # a hidden scene's pictures never leave the grader
                    panels = scene_panels(kept)
                    info["largest"] = panels.pop("largest")
                    info["files"] = {}
                    for kind in KINDS:
                        name = f"{_safe(a.name)}.{_safe(s.name)}.{kind}.png"
                        if a.name not in reuse or not (directory / name).is_file():
                            write_png(directory / name, panels[kind])
                        info["files"][kind] = name
                        written.add(name)
                    h, w = panels["student"].shape[:2]
                    info["size"] = (w, h)
                scene_info[(a.name, s.name)] = info
        sources = {}
        if submission is not None:
            for a in result.assignments:
                names = _files(a.name, course)
                for d in a.diagnostics:
                    if d.get("line") and d.get("file") not in sources:
                        sources[d["file"]] = read_student_lines(Path(submission), d["file"], names)
        page = build_page(result, scene_info, sources, "" if submission is None else str(submission))
        index = directory / INDEX
        write_text(index, page)
        for old in directory.iterdir():
            if _OURS.match(old.name) and old.name not in written and old.is_file():
                old.unlink()
        return index
    except OSError as exc:
        raise ReportError(f"cannot write the report in {directory}: {exc.strerror or exc}") from None
