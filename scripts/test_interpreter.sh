#!/usr/bin/env bash
# scripts/test_interpreter.sh X.Y: the test suite on Python X.Y, in its own .venv-X.Y (make test-interpreters).
# Finds pythonX.Y on PATH or under pyenv; fails, loudly, when it is not there: a skipped interpreter
# would let code that only runs on 3.11+ land.
set -euo pipefail
cd "$(dirname "$0")/.."
v="$1"
py=""
if command -v pyenv >/dev/null 2>&1; then
  for d in "$(pyenv root)"/versions/"$v".*; do [ -x "$d/bin/python$v" ] && py="$d/bin/python$v"; done
fi
[ -n "$py" ] || py="$(command -v "python$v" || true)"
[ -n "$py" ] || { echo "test-interpreters: no Python $v (pyenv install $v, or put python$v on PATH)" >&2; exit 1; }
venv=".venv-$v"
stamp="$venv/.installed"
if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ] || [ requirements.txt -nt "$stamp" ]; then
  rm -rf "$venv"
  "$py" -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
  "$venv/bin/pip" install --quiet -e '.[test,bench]'
  touch "$stamp"
fi
echo "== the test suite on $("$venv/bin/python" --version)"
start=$(date +%s)
# -p no:cacheprovider: the default interpreter's .pytest_cache stays its own
"$venv/bin/python" -m pytest -p no:cacheprovider ${PYTEST_PARALLEL--n 2 --dist loadfile}
echo "== Python $v: $(( $(date +%s) - start )) s"
