#!/usr/bin/env python3
"""Measure the grader on a GPU machine's own driver (NVIDIA through EGL): one prepared run.

Run from the repository root on the machine with the GPU (the device tool copies the
working tree there; carry .venv, the machine has no network):

    .venv/bin/python scripts/device_check.py            # writes under $OUT (default ./device_out)
    .venv/bin/python scripts/device_check.py --quick    # 2 perturbations instead of all

It writes to $OUT:
  devices.json          every EGL device index and the renderer it opens (which one is NVIDIA)
  verify.txt            `grader reference verify` on that device (stored Mesa references vs fresh renders)
  oracle.json           the device's renders of the reference solutions vs the float64 oracle
  robustness.json       reference solutions + the whole tests/corpus graded on the device, per perturbation
  robustness.txt        the same as a table (worst correct variant vs hardest mistake)
  summary.json          exit statuses, seconds, renderer strings
docs/accuracy.md ("NVIDIA") says where the figures go. Exit status 0 when every step ran.

The .venv (≈ 430 MB) is too big to carry (64 MiB in all). Measured recipe for the dependencies, ≈ 33 MB:
pip-download the pinned wheels (cp311), ``pip install --target sp`` them, delete scipy's tests and the
subpackages the grader never imports (signal interpolate integrate spatial io stats optimize fft odr
cluster datasets differentiate misc fftpack constants; keep sparse and linalg: ndimage needs them), then
``tar -cJf .devpy/site.tar.xz sp`` in the repository, ``echo /.devpy/ >> .git/info/exclude`` and carry
``.devpy``. With no importable numpy/scipy/moderngl, this script unpacks that archive to /tmp/devpy and
re-runs itself with it on PYTHONPATH (the machine's python3 must be 3.11 for those wheels).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PROBE = ("import json, sys, moderngl\n"
         "try:\n"
         "    c = moderngl.create_standalone_context(backend='egl', require=330, device_index=int(sys.argv[1]))\n"
         "    print(json.dumps({'renderer': c.info['GL_RENDERER'], 'version': c.info['GL_VERSION']}))\n"
         "except Exception as e:\n"
         "    print(json.dumps({'error': str(e)[:300]}))\n")

ORACLE_JOB = r"""
import json, sys
from grader import oracle, robustness
from grader.sandbox import Worker
from grader.course import Course
course = Course.builtin()
out = {}
with Worker() as w:
    for name in course.names():
        r = w.call(robustness.render_references, timeout=300, course=course, assignment=name)
        if r.status != "ok":
            out[name] = {"error": f"{r.status}: {r.detail}"}
            continue
        out["renderer"] = r.value.renderer
        for scene in course.load(name).scenes:
            image, coverage = r.value.references[scene.name]
            ag = oracle.agreement(image, coverage, oracle.render(scene))
            out[f"{name}/{scene.name}"] = {**ag.__dict__, "passed": ag.passed()}
json.dump(out, open(sys.argv[1], "w"), indent=1)
bad = [k for k, v in out.items() if isinstance(v, dict) and not v.get("passed", False)]
print("oracle disagreements:", bad or "none")
sys.exit(1 if bad else 0)
"""


def run(cmd, out_file: Path | None, env, timeout):
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=timeout)
        rc, text = p.returncode, p.stdout + p.stderr
    except subprocess.TimeoutExpired as exc:
        rc, text = 124, f"timed out after {timeout} s\n{exc.stdout or ''}"
    if out_file:
        out_file.write_text(text)
    print(text[-3000:])
    return {"cmd": " ".join(map(str, cmd[1:])), "rc": rc, "seconds": round(time.monotonic() - t0, 1)}


def _bootstrap() -> None:
    """Re-run with the carried site-packages when the dependencies are not importable here."""
    try:
        import moderngl, numpy, PIL, scipy.ndimage, yaml  # noqa: F401
        return
    except ImportError as exc:
        archive = ROOT / ".devpy" / "site.tar.xz"
        if os.environ.get("DEVICE_CHECK_BOOTSTRAPPED"):
            sys.exit(f"device_check: {archive} was unpacked but the dependencies still do not import ({exc}); "
                     f"is this python {sys.version_info.major}.{sys.version_info.minor} the wheels' version?")
        if not archive.is_file():
            sys.exit(f"device_check: cannot import the grader's dependencies ({exc}) and no {archive} to unpack; "
                     f"see this script's docstring")
    import tarfile

    dest = Path("/tmp/devpy")
    with tarfile.open(archive) as tar:
        tar.extractall(dest)
    site = next(p.parent.parent for p in dest.rglob("numpy/__init__.py"))
    env = {**os.environ, "DEVICE_CHECK_BOOTSTRAPPED": "1",
           "PYTHONPATH": f"{site}:{ROOT}:{os.environ.get('PYTHONPATH', '')}".rstrip(":")}
    os.execve(sys.executable, [sys.executable, *sys.argv], env)


def main() -> int:
    _bootstrap()
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="perturbations 'none' and one diagonal jitter only")
    ap.add_argument("--timeout", type=int, default=420, help="seconds for the corpus run")
    ap.add_argument("--allow-software", action="store_true", help="accept llvmpipe (to try the script on a CPU machine)")
    args = ap.parse_args()
    out = Path(os.environ.get("OUT") or ROOT / "device_out")
    out.mkdir(parents=True, exist_ok=True)
    py = sys.executable
    summary = {"python": py, "steps": {}}

    devices = []
    for index in range(8):
        p = subprocess.run([py, "-c", PROBE, str(index)], capture_output=True, text=True, timeout=60)
        try:
            info = json.loads(p.stdout.strip().splitlines()[-1])
        except (ValueError, IndexError):
            info = {"error": (p.stderr or "no output")[-300:]}
        devices.append({"index": index, **info})
        if "error" in info and index > 0 and "error" in devices[index - 1]:
            break
    (out / "devices.json").write_text(json.dumps(devices, indent=1))
    gpu = [d for d in devices if "renderer" in d and "llvmpipe" not in d["renderer"].lower()]
    summary["devices"] = devices
    if not gpu and args.allow_software:
        gpu = [d for d in devices if "renderer" in d]
    if not gpu:
        summary["error"] = "no EGL device other than llvmpipe opened; nothing measured"
        (out / "summary.json").write_text(json.dumps(summary, indent=1))
        print(summary["error"])
        return 1
    env = {**os.environ, "GRADER_EGL_DEVICE": str(gpu[0]["index"]),
           "PYTHONPATH": f"{ROOT}:{os.environ.get('PYTHONPATH', '')}".rstrip(":")}
    summary["gpu"] = gpu[0]

    steps = summary["steps"]
    steps["verify"] = run([py, "-m", "grader", "reference", "verify"], out / "verify.txt", env, 300)
    steps["oracle"] = run([py, "-c", ORACLE_JOB, str(out / "oracle.json")], None, env, 300)
    cmd = [py, "-m", "grader.robustness", "--json", str(out / "robustness.json")]
    if args.quick:
        cmd += ["--perturbation", "none", "--perturbation", "jitter +0.5x+0.5y"]
    steps["robustness"] = run(cmd, out / "robustness.txt", env, args.timeout)
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    print(json.dumps(summary, indent=1))
    return 0 if all(s["rc"] in (0, 1) for s in steps.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
