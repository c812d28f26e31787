"""Where a course lives: :class:`Course`, its folder as a value (docs/assignments.md, "A course folder").

A course folder holds ``assignments/*.yaml`` (and their handouts, models and textures),
``reference/solutions/<assignment>/``, ``reference/images/`` (built), ``reference/mistakes/``,
``student_template/<assignment>/`` and a mistake corpus (``corpus/<assignment>/<case>/``, or
``tests/corpus/`` as in the grader's repository). No pyproject.toml is needed there.

The repository holding the package is the lecture's course, :meth:`Course.builtin`; a student,
Gradescope or PrairieLearn bundle is a course folder of its own with the package inside. A student
bundle pip-installed (grader/export/wheel.py) carries its course inside the package, in
``grader/bundled_course/``, which :meth:`Course.builtin` then prefers. Nothing
here reads the environment: grader/cli.py resolves ``--course DIR`` (``GRADER_HOME`` its default)
once and hands every verb the :class:`Course`, which passes it on, to worker jobs too (it pickles).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .model import Assignment
from .parse import order_of, parse_assignment
from .yamlcheck import SceneError

PACKAGE_ROOT = Path(__file__).resolve().parent.parent.parent  # the folder holding the grader package
# an installed student bundle's course, inside the package (grader/export/wheel.py BUNDLED writes it)
BUNDLED_COURSE = Path(__file__).resolve().parent.parent / "bundled_course"
MANIFEST = "manifest.json"  # the index of reference/images/ and of reference/mistakes/
CACHE_SIZE = 64  # parsed assignments a Course keeps (a file's every saved version counts)


@dataclass(frozen=True)
class Course:
    """A course folder: its paths, its assignments by name and :meth:`load`, which parses an
    assignment file again only when it changed. Equal and hashable by its folder; its cache of parsed
    files is no part of its value and is not pickled (a worker job's ``course=`` starts with none)."""

    home: Path
    _loaded: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "home", Path(self.home))

    @classmethod
    def builtin(cls) -> Course:
        """The course of the folder that holds the grader package: the repository's own (the lecture's),
        or the bundle's that a student, Gradescope or PrairieLearn runs; in a pip-installed student
        bundle, the course the package carries (``grader/bundled_course/``), found from any folder."""
        return cls(BUNDLED_COURSE if (BUNDLED_COURSE / "assignments").is_dir() else PACKAGE_ROOT)

    def __getstate__(self) -> dict:
        return {"home": self.home}

    def __setstate__(self, state: dict) -> None:
        object.__setattr__(self, "home", Path(state["home"]))
        object.__setattr__(self, "_loaded", {})

    # --- the folders ----------------------------------------------------------------------------------

    @property
    def assignments_dir(self) -> Path:
        return self.home / "assignments"

    @property
    def reference_dir(self) -> Path:
        return self.home / "reference"

    @property
    def solutions_dir(self) -> Path:
        return self.reference_dir / "solutions"

    @property
    def images_dir(self) -> Path:
        return self.reference_dir / "images"

    @property
    def mistakes_dir(self) -> Path:
        """The renders of known mistakes behind the diagnosis hints (grader/diagnosis.py)."""
        return self.reference_dir / "mistakes"

    @property
    def template_dir(self) -> Path:
        return self.home / "student_template"

    @property
    def corpus_dir(self) -> Path:
        """``corpus/``, or ``tests/corpus/`` where only that one is there (the grader's repository)."""
        own, tests = self.home / "corpus", self.home / "tests" / "corpus"
        return own if own.is_dir() or not tests.is_dir() else tests

    def problem(self, given_as: str = "the course folder ") -> str | None:
        """Why the folder is not a course (a sentence naming it as ``given_as`` + the folder, e.g.
        ``--course DIR``), or None when it is one."""
        home = self.home
        if not home.is_dir():
            return f"{given_as}{home}: no such folder"
        if not self.assignments_dir.is_dir():
            return (f"{given_as}{home} is not a course folder: it has no assignments/ folder "
                    f"('grader init DIR' writes a course skeleton)")
        if not any(self.assignments_dir.glob("*.yaml")):
            return (f"{given_as}{home} is not a course folder: {self.assignments_dir} holds no assignment "
                    f"(.yaml) files")
        return None

    # --- the assignments ------------------------------------------------------------------------------

    def names(self) -> list[str]:
        """Assignment names by each file's ``order:`` (0 where it has none), then by name."""
        paths = sorted(self.assignments_dir.glob("*.yaml"))
        return [p.stem for p in sorted(paths, key=lambda p: (order_of(p), p.stem))]

    def file(self, name: str) -> Path:
        """The YAML file of assignment ``name`` (which may not exist)."""
        return self.assignments_dir / f"{name}.yaml"

    def shader_files(self, name: str) -> tuple:
        """(vertex, fragment): the file names of assignment ``name``'s shaders (its ``files:``), as every
        submission, solution, template and corpus case of it holds them."""
        return self.load(name).files

    def load(self, name: str) -> Assignment:
        """Assignment ``name``, validated (SceneError naming file:line, or the known names for an unknown
        one); parsed again only when its YAML file changed (its path, mtime, size or inode): a class, or
        a watch's every save, grades the same assignment over and over (15-25 ms a parse for blinn_phong).
        Only the YAML file is watched: a mesh or texture it names that changes under an unchanged YAML is
        not read again, as a worker, which keeps its own parse (grader.jobs.assignment_for), does not."""
        path = self.file(name)
        try:
            st = path.stat()
        except OSError:
            st = None
        if st is None or not path.is_file():
            raise SceneError(f"unknown assignment {name!r} (have: {', '.join(self.names())})")
        key = (name, str(path.resolve()), st.st_mtime_ns, st.st_size, st.st_ino)
        if key not in self._loaded:
            a = parse_assignment(path)
            if a.name != name:
                raise SceneError(f"{path}:1: 'assignment: {a.name}' must match the file name '{name}'")
            if len(self._loaded) >= CACHE_SIZE:
                self._loaded.clear()
            self._loaded[key] = a
        return self._loaded[key]
