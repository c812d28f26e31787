"""The build backend of a student bundle (PEP 517; the bundle's pyproject.toml names it, in-tree): the bundle
folder, or its zip, pip-installs with nothing to download for the build, and the installed package carries
its course.

``pip install ./bundle`` asks this module for a wheel. The wheel holds the bundle's package (``grader/``)
and, under ``grader/bundled_course/``, the bundle's course: ``assignments/``, ``reference/``,
``student_template/`` and ``BUNDLE.json``. :meth:`grader.course.Course.builtin` finds the course there, so
every verb of the installed ``grader`` works from any folder. ``pip install -e ./bundle`` gets a wheel
that puts the bundle folder itself on the path (the folder is then the course, as when it is run with
``PYTHONPATH=bundle``). The dependencies are the bundle's ``requirements.txt``, pinned.

Only the standard library: pip runs this in an environment with nothing installed.
"""

from __future__ import annotations

import base64
import hashlib
import io
import os
import re
import tarfile
import zipfile
from pathlib import Path

NAME = "shader-grader"
DIST = NAME.replace("-", "_")
TAG = "py3-none-any"
BUNDLED = "grader/bundled_course"  # where the wheel puts the course (grader/course/home.py BUNDLED_COURSE)
COURSE_PARTS = ("assignments", "reference", "student_template", "BUNDLE.json")
DATE = (2020, 1, 1, 0, 0, 0)  # reproducible bytes


def _root() -> Path:
    return Path.cwd()  # PEP 517: the backend runs in the source tree


def version(root: Path) -> str:
    text = (root / "grader" / "__init__.py").read_text()
    found = re.search(r'^__version__\s*=\s*["\']([^"\']+)["\']', text, re.M)
    if not found:
        raise RuntimeError("grader/__init__.py names no __version__")
    return found.group(1)


def requirements(root: Path) -> list[str]:
    path = root / "requirements.txt"
    lines = path.read_text().splitlines() if path.is_file() else []
    return [line.strip() for line in lines if line.strip() and not line.lstrip().startswith("#")]


def metadata(root: Path) -> str:
    lines = ["Metadata-Version: 2.1", f"Name: {NAME}", f"Version: {version(root)}",
             "Summary: shader-grader, with the course it was exported for (grader export student)",
             "Requires-Python: >=3.10"]
    lines += [f"Requires-Dist: {r}" for r in requirements(root)]
    readme = root / "README.md"
    if readme.is_file():
        lines += ["Description-Content-Type: text/markdown", "", readme.read_text()]
    return "\n".join(lines) + "\n"


def _dist_info(root: Path) -> dict[str, bytes]:
    info = f"{DIST}-{version(root)}.dist-info"
    return {f"{info}/METADATA": metadata(root).encode(),
            f"{info}/WHEEL": (f"Wheel-Version: 1.0\nGenerator: grader export student\nRoot-Is-Purelib: true\n"
                              f"Tag: {TAG}\n").encode(),
            f"{info}/entry_points.txt": b"[console_scripts]\ngrader = grader.cli:main\n",
            f"{info}/top_level.txt": b"grader\n"}


def _tree(root: Path, part: str, under: str = "") -> list[tuple[str, Path]]:
    """(name in the archive, file) for every file of ``root/part`` (a file or a folder), ``under`` a folder of
    the archive: no caches, no links."""
    base = root / part
    prefix = f"{under}/" if under else ""
    if base.is_file() and not base.is_symlink():
        return [(f"{prefix}{part}", base)]
    if not base.is_dir():
        return []
    return [(f"{prefix}{p.relative_to(root).as_posix()}", p) for p in sorted(base.rglob("*"))
            if p.is_file() and not p.is_symlink() and "__pycache__" not in p.parts and p.suffix != ".pyc"]


def _write_wheel(directory: str, files: list[tuple[str, bytes]], root: Path) -> str:
    name = f"{DIST}-{version(root)}-{TAG}.whl"
    info = f"{DIST}-{version(root)}.dist-info"
    records = []
    target = Path(directory) / name
    tmp = target.with_name(f".{name}.tmp")
    with zipfile.ZipFile(tmp, "w") as zf:
        for arcname, data in files + sorted(_dist_info(root).items()):
            entry = zipfile.ZipInfo(arcname, date_time=DATE)
            entry.external_attr = 0o644 << 16
            # PNGs are compressed already: stored, they install as fast and the wheel is no larger
            entry.compress_type = zipfile.ZIP_STORED if arcname.endswith(".png") else zipfile.ZIP_DEFLATED
            zf.writestr(entry, data)
            digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
            records.append(f"{arcname},sha256={digest},{len(data)}")
        records.append(f"{info}/RECORD,,")
        entry = zipfile.ZipInfo(f"{info}/RECORD", date_time=DATE)
        entry.external_attr = 0o644 << 16
        zf.writestr(entry, "\n".join(records) + "\n", compress_type=zipfile.ZIP_DEFLATED)
    os.replace(tmp, target)
    return name


def wheel_files(root: Path) -> list[tuple[str, bytes]]:
    """The installed package: grader/ as the bundle holds it, and the course under grader/bundled_course/."""
    files = [(name, path.read_bytes()) for name, path in _tree(root, "grader") if not name.startswith(f"{BUNDLED}/")]
    for part in COURSE_PARTS:
        files += [(name, path.read_bytes()) for name, path in _tree(root, part, BUNDLED)]
    return files


# --- the PEP 517 / PEP 660 hooks --------------------------------------------------------------------------

def get_requires_for_build_wheel(config_settings=None) -> list[str]:
    return []


def get_requires_for_build_editable(config_settings=None) -> list[str]:
    return []


def get_requires_for_build_sdist(config_settings=None) -> list[str]:
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None) -> str:
    root = _root()
    info = f"{DIST}-{version(root)}.dist-info"
    for name, data in _dist_info(root).items():
        path = Path(metadata_directory) / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
    return info


prepare_metadata_for_build_editable = prepare_metadata_for_build_wheel


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None) -> str:
    root = _root()
    return _write_wheel(wheel_directory, wheel_files(root), root)


def build_editable(wheel_directory, config_settings=None, metadata_directory=None) -> str:
    """The bundle folder itself on the path: its package, and the folder as the course."""
    root = _root()
    return _write_wheel(wheel_directory, [(f"{DIST}.pth", f"{root.resolve()}\n".encode())], root)


def build_sdist(sdist_directory, config_settings=None) -> str:
    root = _root()
    base = f"{DIST}-{version(root)}"
    name = f"{base}.tar.gz"
    buffer = io.BytesIO()
    with tarfile.open(fileobj=buffer, mode="w:gz") as tar:
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        data = metadata(root).encode()
        info.size, info.mode = len(data), 0o644
        tar.addfile(info, io.BytesIO(data))
        for part in ("grader", "pyproject.toml", "README.md", "requirements.txt", *COURSE_PARTS):
            for arcname, path in _tree(root, part, base):
                tar.add(path, arcname=arcname, recursive=False)
    (Path(sdist_directory) / name).write_bytes(buffer.getvalue())
    return name
