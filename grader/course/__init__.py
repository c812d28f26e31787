"""The course: its folder and what is in it, read and checked (docs/assignments.md, "A course folder").

``yamlcheck`` reads YAML safely and checks it (file:line errors); ``parse`` turns an assignment file
into the objects of ``model``; ``assets`` reads the PNG and OBJ files it names; ``transforms`` holds
the matrices; ``design`` checks the ``design:`` key.
"""
