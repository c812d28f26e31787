"""The report's edge: read what the page needs (thresholds, the student's files again), write the folder.

Every file is written atomically (:mod:`grader.atomic`) and ``index.html`` last, so a
browser, or a rerun after a kill, sees either the old page or the new one with all its
images in place. PNGs of an earlier report that the new page no longer shows (a scene
that became hidden, an assignment no longer submitted) are removed afterwards.

Under grader watch (a :class:`PanelStore`) a panel's file name carries a digest of what it
shows (``blinn_phong.ambient.3f09c2d1a4b5e6f7.gate.png``): a picture that did not change
since the last write (a reference, a scene the save did not change, an assignment not
re-graded) is neither drawn nor encoded again, and one that did gets a new name, so a page
never shows an image of another run than its own, whatever a browser cached.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path, PurePosixPath

from ..atomic import write_bytes, write_text
from ..course import Course
from ..images import quick_png_bytes
from ..result import SubmissionResult
from ..submission import SHADER_FILES, read_shader
from .page import build_page
from .panels import KINDS, codes, scene_panels

INDEX = "index.html"
_OURS = re.compile(r"^[A-Za-z0-9_-]+\.[A-Za-z0-9_-]+(?:\.[0-9a-f]{16})?\.(?:%s|frame)\.png$" % "|".join(KINDS))


class ReportError(Exception):
    """The report folder cannot be written (the message names the folder and why)."""


class PanelStore:
    """What grader watch keeps between its writes of one report folder: the panels this process wrote
    there (by file name, which carries the digest of the pixels), and each heat map's largest difference."""

    def __init__(self) -> None:
        self.files: set[str] = set()
        self.largest: dict[str, int] = {}
        self.encoded = 0  # PNGs encoded by the last write (the rest were reused)

    def has(self, directory: Path, name: str) -> bool:
        return name in self.files and (directory / name).is_file()


def _digest(*parts) -> bytes:
    """8 bytes of SHA-1 over the parts: it names a picture, it guards nothing (twice as quick as BLAKE2b here,
    4 against 8 ms over a save's 36 panels)."""
    h = hashlib.sha1(usedforsecurity=False)
    for part in parts:
        if isinstance(part, bytes):
            h.update(part)
        else:  # an array: its shape and bytes
            h.update(repr(part.shape).encode())
            h.update(part.tobytes())
    return h.digest()[:8]


def _write_png(path: Path, rgb, durable: bool) -> None:
    write_bytes(path, quick_png_bytes(rgb), durable)


def _panel_names(stem: str, kept, store: PanelStore | None):
    """(kind -> file name, the render and reference as 8-bit, or None where no pixel is needed)."""
    if store is None:
        return {kind: f"{stem}.{kind}.png" for kind in KINDS}, None
    student, reference = codes(kept.image), codes(kept.reference)
    d_student, d_reference = _digest(student), _digest(reference)
    keys = {"student": d_student, "reference": d_reference,
            "difference": _digest(d_student, d_reference, kept.coverage, kept.reference_coverage, kept.nonfinite),
            "gate": _digest(d_student, kept.failing, kept.nonfinite)}
    return {kind: f"{stem}.{keys[kind].hex()}.{kind}.png" for kind in KINDS}, (student, reference)


def _scene_files(directory: Path, stem: str, kept, store: PanelStore | None, durable: bool):
    """One scene's four panels on disk: (kind -> file name, the largest difference, how many were encoded).
    Under a store, a panel already there under its content's name is kept as is."""
    names, u8 = _panel_names(stem, kept, store)
    todo = [k for k in KINDS if store is None or not store.has(directory, names[k])
            or (k == "difference" and names[k] not in store.largest)]
    panels = scene_panels(kept, todo, u8) if todo else {}
    largest = panels.pop("largest") if "largest" in panels else store.largest[names["difference"]]  # type: ignore
    for kind in todo:
        _write_png(directory / names[kind], panels[kind], durable)
    return names, largest, len(todo)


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
                 store: PanelStore | None = None) -> Path:
    """Write ``directory/index.html`` and its PNGs; return the index's path. Raises ReportError.

    ``course``: what the result was graded against (the scenes' thresholds and textures shown).
    ``images``: assignment -> render label (a scene, or ``scene@k`` for frame k) -> SceneImages.
    ``store``: grader watch's (:class:`PanelStore`): the panels named by their content, the ones it
    wrote before and still finds kept, nothing fsync'd (a view rewritten on every save); without,
    ``<assignment>.<scene>.<kind>.png`` as docs/report.md names them, each file fsync'd."""
    directory = Path(directory)
    images = images or {}
    durable = store is None
    encoded = 0
    try:
        if directory.exists() and not directory.is_dir():
            raise ReportError(f"{directory}: exists and is not a folder")
        directory.mkdir(parents=True, exist_ok=True)
        scene_info, written = {}, set()
        tasks: list = []  # (the scene's info, its files' stem, its SceneImages)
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
                            stem = f"{_safe(a.name)}.{_safe(s.name)}_{f.index}"
                            pixels = codes(frame_images.image)
                            name = f"{stem}.frame.png" if store is None else f"{stem}.{_digest(pixels).hex()}.frame.png"
                            if store is None or not store.has(directory, name):
                                _write_png(directory / name, pixels, durable)
                                encoded += 1
                            info["frames"][f.index] = name
                            written.add(name)
                kept = kept_all.get(label)
                if kept is not None and not s.hidden:  # a hidden scene's pictures never leave the grader
                    tasks.append((info, f"{_safe(a.name)}.{_safe(s.name)}", kept))
                    h, w = kept.image.shape[:2]
                    info["size"] = (w, h)
                scene_info[(a.name, s.name)] = info
        done = [_scene_files(directory, stem, kept, store, durable) for _, stem, kept in tasks]
        for (info, _, _), (names, largest, count) in zip(tasks, done):
            info["files"], info["largest"] = names, largest
            written.update(names.values())
            encoded += count
            if store is not None:
                store.largest[names["difference"]] = largest
        sources = {}
        if submission is not None:
            for a in result.assignments:
                names = _files(a.name, course)
                for d in a.diagnostics:
                    if d.get("line") and d.get("file") not in sources:
                        sources[d["file"]] = read_student_lines(Path(submission), d["file"], names)
        page = build_page(result, scene_info, sources, "" if submission is None else str(submission))
        index = directory / INDEX
        write_text(index, page, durable)
        for old in directory.iterdir():
            if _OURS.match(old.name) and old.name not in written and old.is_file():
                old.unlink()
        if store is not None:
            store.files = written
            store.largest = {n: v for n, v in store.largest.items() if n in written}
            store.encoded = encoded
        return index
    except OSError as exc:
        raise ReportError(f"cannot write the report in {directory}: {exc.strerror or exc}") from None
