"""The course as a frozen value: :class:`Course` (its folder, its paths, its assignments by name and
``load()``) and the reader of what is in it (docs/architecture.md has the map).

``yamlcheck`` reads YAML safely and checks it (file:line errors) for every reader of a course file;
``parse`` turns an assignment file into the objects of ``model``; ``assets`` reads the PNG and OBJ
files it names and their digests; ``transforms`` holds the matrices; ``design`` checks the
``design:`` key; ``home`` is :class:`Course`. Nothing here reads the environment or imports a verb.
"""

from .home import MANIFEST, Course

__all__ = ["Course", "MANIFEST"]
