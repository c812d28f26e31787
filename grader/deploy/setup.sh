#!/usr/bin/env bash
# Builds a grading machine, once, as root: Gradescope runs it when it builds the autograder image,
# the PrairieLearn Dockerfile runs it, and so does 'make clean-machine-test' on a minimal Debian 12 root.
# It installs system-packages.txt, creates a virtual environment with the pinned dependencies
# (requirements.txt) and ends with 'grader reference verify': an image whose Mesa renders the
# reference solutions differently from the stored references fails here, not when students submit.
set -euo pipefail
SOURCE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
VENV="${GRADER_VENV:-/autograder/venv}"
export DEBIAN_FRONTEND=noninteractive
apt-get update
# shellcheck disable=SC2046  # one package name a line, no spaces
apt-get install -y --no-install-recommends $(grep -v '^[[:space:]]*\(#\|$\)' "$SOURCE/system-packages.txt")
python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install --no-cache-dir --disable-pip-version-check -r "$SOURCE/requirements.txt"
cd "$SOURCE"
export GRADER_HOME="$SOURCE" PYTHONPATH="$SOURCE"
# an EGL context first: its message names the missing library when a package above is not enough
"$VENV/bin/python" -c "import moderngl; print('OpenGL:', moderngl.create_standalone_context(backend='egl').info['GL_RENDERER'])"
"$VENV/bin/python" -m grader reference verify
