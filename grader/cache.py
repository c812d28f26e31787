"""An on-disk cache of graded assignment documents, keyed by everything that decides them.

Rerunning unchanged work (a student pressing ``grader check`` twice, a TA regrading a
class after fixing one student's file) should cost nothing. The key is the sha256 of:
the submission's shader bytes, file names and problems; the assignment's YAML bytes and
each scene's ``render_hash`` (mesh bytes included); each scene's reference key (the
manifest's key and the stored PNG's bytes, or the solution's hash); the renderer string;
the grader version; and the grader package's own files (so editing a threshold rule or the
comparison in a checkout can never serve an old verdict). Any change is a miss.

Only complete documents are cached (a crash or timeout is never), and never when the
caller wants images (they are not stored). Entries are written atomically; a corrupt or
unreadable entry is a miss. Lives in ``$XDG_CACHE_HOME/shader-grader`` (default
``~/.cache/shader-grader``); ``GRADER_NO_CACHE=1`` turns it off; ``GRADER_CACHE_DIR``
moves it.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from . import __version__

SUBDIR = "shader-grader"
_CODE_DIGEST: str | None = None


def enabled() -> bool:
    return os.environ.get("GRADER_NO_CACHE", "").strip() not in ("1", "true", "yes")


def cache_dir() -> Path:
    if os.environ.get("GRADER_CACHE_DIR"):
        return Path(os.environ["GRADER_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / SUBDIR


def code_digest() -> str:
    """sha256 over the grader package's files, code and data (read once per process)."""
    global _CODE_DIGEST
    if _CODE_DIGEST is None:
        h = hashlib.sha256()
        root = Path(__file__).resolve().parent
        for path in sorted(p for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts):
            h.update(str(path.relative_to(root)).encode())
            h.update(path.read_bytes())
        _CODE_DIGEST = h.hexdigest()
    return _CODE_DIGEST


def _reference_part(store, scene, variant=None) -> str:
    entry = store.stored_entry(scene, variant)
    if entry is not None:
        png = store.images_dir / entry["file"]
        try:
            data = png.read_bytes()
        except OSError:
            data = b"absent"
        return f"stored:{entry.get('key')}:{hashlib.sha256(data).hexdigest()}"
    sol = store.solution_hash(scene.assignment, variant)
    return f"rendered:{sol}" if sol is not None else "missing"


class _Digest:
    """sha256 over labelled, length-prefixed parts (so no two sequences of parts collide)."""

    def __init__(self):
        self.h = hashlib.sha256()

    def part(self, label: str, data) -> None:
        if isinstance(data, str):
            data = data.encode("utf-8", "surrogateescape")
        self.h.update(f"{label}:{len(data)}:".encode())
        self.h.update(data)

    def hexdigest(self) -> str:
        return self.h.hexdigest()


def assignment_digest(assignment, store, mistakes_digest: str = "") -> str:
    """Everything of the course that decides one assignment's grade, whoever the student: the grader's
    version and code, the assignment's YAML, each render's hash (meshes and textures included) and
    references, the accepted variants' too (the stored PNG's bytes and its key, or the solution's hash), and the known-mistake
    store behind the hints. The one answer to "is this result stale" for the document cache
    (:func:`grading_key`) and for ``grader grade``'s gradebook."""
    d = _Digest()
    d.part("version", __version__)
    d.part("code", code_digest())
    d.part("yaml", Path(assignment.path).read_bytes())
    for scene in (r for s in assignment.scenes for r in s.renders):
        d.part("scene", f"{scene.label}:{scene.render_hash}")
        d.part("reference", _reference_part(store, scene))
        for variant in assignment.variants:
            d.part(f"variant {variant.name}", _reference_part(store, scene, variant.name))
    if mistakes_digest:
        d.part("mistakes", mistakes_digest)
    return d.hexdigest()


def grading_key(assignment, sources, store, renderer: str, mistakes_digest: str = "") -> str:
    """The cache key of one assignment of one submission (see the module docstring)."""
    d = _Digest()
    d.part("course", assignment_digest(assignment, store, mistakes_digest))
    d.part("renderer", renderer)
    d.part("vertex", sources.vertex if sources.vertex is not None else b"\x00missing")
    d.part("fragment", sources.fragment if sources.fragment is not None else b"\x00missing")
    d.part("names", f"{sources.vertex_name}|{sources.fragment_name}")
    d.part("problems", json.dumps([str(p) for p in sources.problems]))
    return d.hexdigest()


class DocCache:
    """get(key) -> document or None; put(key, document)."""

    def __init__(self, directory: Path | None = None):
        self.directory = Path(directory) if directory is not None else cache_dir()
        self.hits = 0
        self.misses = 0

    def _path(self, key: str) -> Path:
        return self.directory / "graded" / key[:2] / f"{key}.json"

    def get(self, key: str) -> dict | None:
        try:
            doc = json.loads(self._path(key).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            self.misses += 1
            return None
        if not isinstance(doc, dict) or doc.get("key") != key or not isinstance(doc.get("doc"), dict):
            self.misses += 1
            return None
        self.hits += 1
        return doc["doc"]

    def put(self, key: str, document: dict) -> None:
        from .atomic import write_text

        try:
            write_text(self._path(key), json.dumps({"key": key, "doc": document}))
        except OSError:
            pass  # a read-only or full cache directory costs speed, never a result
