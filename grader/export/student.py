"""What a student bundle tells the student (its README.md) and how it installs (its pyproject.toml).

The README is written for students of the exported course: how to install the bundle (pip, into a
virtual environment; the installed ``grader`` carries the course and works from any folder), check,
watch, report, what the output means, and what to do on Linux, WSL, macOS and Windows. It names the
course's own assignments and files, never the grader's repository (its ``make`` targets, its
instructor steps).
"""

from __future__ import annotations

import json

from .. import __version__


def student_pyproject(requirements: str) -> str:
    deps = [line.strip() for line in requirements.splitlines() if line.strip() and not line.lstrip().startswith("#")]
    listed = "".join(f"    {json.dumps(d)},\n" for d in deps)  # JSON's string quoting is valid TOML
    return f"""# A student bundle of shader-grader {__version__} ('grader export student'). 'pip install .' here, or of the
# bundle's zip, builds the package with grader/export/wheel.py in this folder (nothing is downloaded for the
# build) and installs it with the course inside: the installed 'grader' finds its course from any folder.
[build-system]
requires = []
build-backend = "grader.export.wheel"
backend-path = ["."]

[project]
name = "shader-grader"
version = "{__version__}"
requires-python = ">=3.10"
dependencies = [
{listed}]

[project.scripts]
grader = "grader.cli:main"
"""


def student_readme(course, assignments: list[str], system_packages: list[str]) -> str:
    """``system_packages``: grader/deploy/system-packages.txt's list (the apt line)."""
    loaded = [course.load(name) for name in assignments]
    first = loaded[0]
    vert, frag = first.files
    listing = "\n".join(f"- `{a.name}/`: {a.title} (`{a.files[0]}` and `{a.files[1]}`; handout "
                        f"`assignments/{a.name}.md`)" for a in loaded)
    hidden = sum(s.hidden for a in loaded for s in a.scenes)
    hidden_words = (f"{hidden} scene(s) are hidden: your instructor grades them after the deadline. This bundle "
                    f"does not hold their reference images, so here they show as `after the deadline (hidden)` "
                    f"and every total is over the visible scenes (\"total 30/40 points on the visible scenes\")."
                    if hidden else "No scene is hidden: this bundle grades every scene as your instructor does.")
    packages = " ".join(system_packages)
    return f"""# Check your shaders before you submit them

This folder is the course's grader (shader-grader {__version__}) with the assignments, their handouts
and the reference images of their visible scenes. It grades your shaders on your own machine the way
the course grades them. {hidden_words}

The assignments (one folder each in your work, each with its two shaders):

{listing}

## 1. Install (once)

You need Python 3.10 to 3.13 and OpenGL 3.3 (on Linux, Mesa's EGL libraries: see "Your system" below for
Linux, WSL 2, macOS and Windows). From the folder that holds this README:

    python3 -m venv ~/shader-venv
    ~/shader-venv/bin/pip install .

`pip install .` builds the grader from this folder (nothing to download for that) and installs it
with the course inside it; pip downloads its dependencies (numpy, scipy, moderngl, ...) from PyPI. If
you were given the bundle as a zip, `~/shader-venv/bin/pip install bundle.zip` does the same. The installed
`grader` carries the course and works from any folder; keep this folder for the handouts
(`assignments/<name>.md`) and `student_template/`. Check the install with
`~/shader-venv/bin/grader --version`. (`source ~/shader-venv/bin/activate` lets you type `grader`
alone.)

## 2. Start from the template

    cp -r student_template ~/my-shaders

The starter shaders compile and render, but fail every scene. The handouts (`assignments/<name>.md`)
give each model's formula, the uniforms the grader sets and pictures of the reference images.

## 3. Check

    ~/shader-venv/bin/grader check ~/my-shaders                          # every assignment
    ~/shader-venv/bin/grader check ~/my-shaders --assignment {first.name}  # just one
    ~/shader-venv/bin/grader check ~/my-shaders --report ~/my-report     # and an HTML report

An assignment whose folder is missing is graded "not submitted", 0 points. The exit status is 0 when
every assignment passed, 1 when one did not, 2 when nothing could be graded (no such folder, no
OpenGL). `--report DIR` writes `DIR/index.html`: your render, the reference and where they differ,
scene by scene. `--json FILE` writes the result as JSON.

## 4. Watch while you work

    ~/shader-venv/bin/grader watch ~/my-shaders --assignment {first.name} --report /tmp/{first.name}-report

It grades once, then again each time you save a shader (in about 0.2 s: one grading process stays
warm) and redraws the table. With `--report` it prints `report: http://127.0.0.1:PORT/`: open it and
the page reloads itself after every save. Ctrl-C stops it.

## What the output means

    assignment  scene            SSIM    gate    points  verdict
    {first.name:<11} rotated_camera   0.9871  12.40%  0/2     fail

- **SSIM** compares your image with the reference over the object (1.0000 = identical). It is shown,
  but does not decide alone: a harmless one-pixel shift lowers it more than some real mistakes.
- **gate** is the fraction of the object's pixels whose colour lies outside what the reference shows
  in the same place (allowing a pixel of shift and a few 1/255 of rounding). A scene passes when the
  gate is at most the scene's limit (the handout gives it) and SSIM reaches its floor.
- **points** and **verdict**: `pass`, `fail`, `partial` (close: part of the points), `timed out` (the
  scene did not finish within its time limit), `after the deadline (hidden)` (a hidden scene).
- Below the table: compile errors as `{first.name}/{frag}:16: <message>`, on **your** file and line;
  for each failing scene what it tests (your best hint); `Hint: the render looks like ...` when your
  render clearly matches a known mistake, or is still the starter template's.
- `warning: ... portability: ...`: your shader works with this grader's driver, but the Khronos
  reference compiler (and a stricter driver) refuses or deprecates something on that line. A warning
  costs no points unless your instructor made the assignment strict.

## Your system

The grader opens its OpenGL context through EGL on Linux and WSL 2 (GLX where EGL cannot and there is a
display), CGL on macOS and WGL on Windows. The last line of `grader check` names the renderer and, in
brackets, the one it used. Linux was tested; WSL 2, macOS and Windows were not (no such machine was
available), so what their sections say is expected, not tried. When in doubt, submit: the course's
grader, on Linux, decides.

**Linux (tested).** The course's grading server renders on the CPU with Mesa (llvmpipe), through EGL.
Debian or Ubuntu:

    sudo apt-get install {packages}

Fedora (not tried): `sudo dnf install python3 mesa-libEGL mesa-dri-drivers`. Then install as in step 1.
On a machine with neither EGL nor a display, install `xvfb xauth` and run
`GRADER_GL=glx xvfb-run -a ~/shader-venv/bin/grader check ~/my-shaders`.

**Windows: WSL 2 (recommended).** WSL 2 runs a real Linux, so the Linux steps apply unchanged, with the
course grader's own driver. In PowerShell as administrator: `wsl --install -d Ubuntu`, restart, open
Ubuntu, run the `apt-get` line above (Ubuntu 22.04's Python is 3.10, 24.04's 3.12: both work), then
step 1 there. Keep this folder and your shaders in the Linux home (`~/`): files there are faster to read
than under `/mnt/c` (from `/mnt/c`, `grader watch` should still see saves, by polling). With WSLg, Mesa may
render on your GPU (the renderer then names `D3D12`); `GALLIUM_DRIVER=llvmpipe` before the command
renders on the CPU, as the course's grader does. The report's `http://127.0.0.1:PORT/` opens in a
Windows browser.

**Windows itself.** Python 3.10 to 3.13, 64-bit, from python.org. In PowerShell, from this folder:

    py -3.12 -m venv $HOME\\shader-venv
    ~\\shader-venv\\Scripts\\pip install .
    ~\\shader-venv\\Scripts\\grader check my-shaders

OpenGL comes from your graphics card's driver: a virtual machine or a Remote Desktop session may offer
no OpenGL 3.3, and the grader then says it cannot open a context (update the driver, or use WSL 2).

**macOS.** Python 3.10 to 3.13 (python.org or Homebrew); macOS has OpenGL built in, with nothing else to
install. On an Intel Mac run `xcode-select --install` first (pip builds one dependency, glcontext, from
source there). Then step 1 as written. macOS compiles GLSL 3.30 to 4.10 core, but no GLSL ES and no GLSL
1.10 or 1.20: for an assignment in one of those, `grader check` says so in one message and names what to
use instead (Linux, WSL 2, or submitting).

On macOS and Windows the portability warnings (the Khronos reference compiler) are not available; the
grader says so, and grades the same.

**It says it cannot open a context?**

- `cannot open a headless OpenGL context through EGL`: install the Linux packages above; on a desktop,
  `GRADER_GL=glx` uses your display instead.
- `cannot open an OpenGL context through GLX`: there is no X display: run under `xvfb-run -a` (package
  `xvfb`), or install the EGL packages.
- `cannot open an OpenGL 3.3 core context through macOS's OpenGL (CGL)` or `Windows' OpenGL (WGL)`: see
  macOS or Windows above; WSL 2 or a Linux machine is the tested way.

`grader check` then stops with exit status 2, having graded nothing.
"""
