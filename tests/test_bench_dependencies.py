"""The bench extra (scikit-image, matplotlib) is the bench's alone: requirements.txt, what a Gradescope or
PrairieLearn image installs, lacks it, so no module a student, a grading image or `grader check`, `grade`,
`export` runs may import it, and the bench imports it only inside its functions (`grader --help` imports
grader/bench/__init__.py)."""

from __future__ import annotations

import argparse
import ast
import os
import re
from pathlib import Path

from conftest import ROOT, run_cli, solution

from grader.bench import command as bench

PACKAGE = ROOT / "grader"
BENCH = PACKAGE / "bench"


def imported_modules(tree: ast.AST):
    """(top-level module name, node) for every absolute import in the tree."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name.split(".")[0], node
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.split(".")[0], node


def bench_extra_in_pyproject() -> set[str]:
    text = (ROOT / "pyproject.toml").read_text()
    extra = re.search(r"^bench = \[(.*?)\]", text, re.M | re.S)
    assert extra, "pyproject.toml lost its bench extra"
    return {re.split(r"[<>=!~;\[ ]", name, maxsplit=1)[0] for name in re.findall(r'"([^"]+)"', extra.group(1))}


def test_the_bench_extra_is_not_a_runtime_requirement():
    assert bench_extra_in_pyproject() == set(bench.BENCH_EXTRA.values())
    runtime = {re.split(r"[<>=!~; ]", line, maxsplit=1)[0].lower()
               for line in (ROOT / "requirements.txt").read_text().splitlines()
               if line.strip() and not line.lstrip().startswith("#")}
    assert "moderngl" in runtime and not runtime & set(bench.BENCH_EXTRA.values()), runtime


def test_no_shipped_module_outside_the_bench_imports_the_bench_extra():
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if BENCH in path.parents:
            continue
        for module, node in imported_modules(ast.parse(path.read_text(), str(path))):
            if module in bench.BENCH_EXTRA:
                found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {module}")
    assert not found, found


def test_the_bench_imports_its_extra_only_inside_functions():
    found = []
    for path in sorted(BENCH.rglob("*.py")):
        tree = ast.parse(path.read_text(), str(path))
        nested = {id(node) for fn in ast.walk(tree) if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef))
                  for node in ast.walk(fn)}
        for module, node in imported_modules(tree):
            if module in bench.BENCH_EXTRA and id(node) not in nested:
                found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {module} at module level")
    assert not found, found


def test_check_grades_where_the_bench_extra_cannot_be_imported(tmp_path):
    """What a grading image is: the parent and its spawn'd worker run with skimage and matplotlib that fail
    when imported (an error, not an ImportError, so no fallback can hide an import)."""
    poison = tmp_path / "poison"
    for module in bench.BENCH_EXTRA:
        (poison / module).mkdir(parents=True)
        (poison / module / "__init__.py").write_text(f"raise RuntimeError('{module} imported: the bench extra')\n")
    sub = tmp_path / "sub" / "phong"
    sub.mkdir(parents=True)
    vert, frag = solution("phong")
    (sub / "shader.vert").write_text(vert)
    (sub / "shader.frag").write_text(frag)
    path = os.pathsep.join(p for p in (str(poison), str(ROOT), os.environ.get("PYTHONPATH", "")) if p)
    env = dict(os.environ, PYTHONPATH=path)
    assert run_cli("--help", env=env).returncode == 0
    result = run_cli("check", sub, "--assignment", "phong", "--json", tmp_path / "r.json", env=env)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    assert "imported: the bench extra" not in result.stdout + result.stderr


def test_bench_without_its_extra_says_how_to_install_it(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(bench, "BENCH_EXTRA", {"no_such_module_for_the_bench": "no-such-package"})
    args = argparse.Namespace(out=str(tmp_path / "out"), quick=True, corpus=None, smoke=False)
    assert bench.run(args) == bench.EXIT_UNUSABLE
    err = capsys.readouterr().err
    assert "no-such-package not installed" in err and ".[bench]" in err
    assert not (tmp_path / "out").exists()  # refused before anything is written
