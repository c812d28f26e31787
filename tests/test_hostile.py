"""Hostile and broken submissions: each is a clear graded failure in bounded time.

Everything goes through the real runner and sandbox worker (the session ``worker``), so a
hang is a timeout the worker is killed for, and a compiler crash is a dead worker that is
replaced; nothing may surface as a traceback or leak a file's contents. The measured
times are in docs/security.md.
"""

from __future__ import annotations

import json
import os

import pytest

from conftest import COURSE, copy_solution, run_cli, solution
from grader.glsl import MAX_SOURCE_BYTES

VERT, FRAG = solution("blinn_phong")
HEAD = "#version 330 core\nout vec4 fragColor;\n"


def _only(doc):
    (a,) = doc["assignments"]
    return a


def _text(doc) -> str:
    return json.dumps(doc)


def _assert_clean_failure(a, status=None):
    assert a["passed"] is False
    assert a["score"] == 0
    if status:
        assert a["status"] == status, a
    text = json.dumps(a)
    assert "Traceback" not in text and 'File "' not in text


def macro_bomb(levels=40) -> str:
    lines = [HEAD, "#define A0 1.0"]
    lines += [f"#define A{i} (A{i - 1}+A{i - 1})" for i in range(1, levels + 1)]
    lines.append(f"void main() {{ fragColor = vec4(A{levels}); }}")
    return "\n".join(lines) + "\n"


def long_expression(terms=100_000) -> str:
    # "a+a+...": 200 KB, under the size limit, so it reaches the compiler
    return HEAD + "uniform float a;\nvoid main() { fragColor = vec4(" + "+".join(["a"] * terms) + "); }\n"


def test_macro_bomb_times_out(write_submission):
    """In a fresh worker: the bomb's preprocessor grows until the 4 GB address-space limit stops it (a
    crash, after 7.5 s and more here); a session worker that already maps much of that limit (the
    references and hint renders of every assignment it graded) crashed before the 3 s timeout."""
    from grader import runner
    from grader.sandbox import Worker

    with Worker() as fresh:
        doc = runner.grade_folder(write_submission({"blinn_phong": (VERT, macro_bomb())}), "blinn_phong",
                                  runner.Options(COURSE, timeout=3), worker=fresh).result.to_json()
    a = _only(doc)
    _assert_clean_failure(a, "timed_out")
    # stopped by the job's own 3 s limit while compiling, and not retried (a hung compiler hangs again)
    assert a["errors"][0].startswith("timed out after 3 s while compiling") and a["stage"] == "compiling"


def test_huge_expression_crashes_the_compiler_not_the_grader(grade_folder, write_submission):
    doc = grade_folder(write_submission({"blinn_phong": (VERT, long_expression())}), "blinn_phong", timeout=20)
    a = _only(doc)
    _assert_clean_failure(a, "crashed")
    assert "the shader compiler crashed" in a["errors"][0]
    # the worker was replaced: the next submission grades normally
    again = grade_folder(write_submission({"blinn_phong": (VERT, FRAG)}), "blinn_phong")
    assert _only(again)["passed"]


def test_runaway_loop_is_bounded(grade_folder, write_submission):
    frag = FRAG.replace("fragColor = vec4(",
                        "float x = 0.0;\n    while (x >= 0.0) x += 1.0;\n    fragColor = vec4(x + ")
    a = _only(grade_folder(write_submission({"blinn_phong": (VERT, frag)}), "blinn_phong", timeout=4))
    # llvmpipe ends the loop after 65,535 iterations per fragment: ~7 s for the big sphere of rotated_camera,
    # far past its limit (100 x the reference's ~10 ms) on a quiet machine. Under load the reference's own
    # time, and so the limit, grows: any scene may then finish inside its limit (seen once for rotated_camera,
    # Python 3.13 beside another test process) and fail by its (white) image: no scene earns a point
    _assert_clean_failure(a)
    assert a["status"] == "timed_out" and any(s.get("timed_out") for s in a["scenes"])
    assert all(s["points"] == 0 for s in a["scenes"])
    assert sum("did not finish rendering" in e for e in a["errors"]) == 1
    # bounded by the limits, not by the loop: each timed-out scene ran against a limit of its own
    assert all(s["time_limit_s"] >= 0.5 for s in a["scenes"] if s.get("timed_out"))


def test_six_megabyte_file_is_refused_unread(grade_folder, write_submission):
    big = (FRAG + "// " + "x" * 100 + "\n") * (6_000_000 // len(FRAG))
    assert len(big) > 6_000_000 > MAX_SOURCE_BYTES
    a = _only(grade_folder(write_submission({"blinn_phong": (VERT, big)}), "blinn_phong"))
    _assert_clean_failure(a)
    assert f"{MAX_SOURCE_BYTES:,} bytes" in a["errors"][0] and "shader.frag" in a["errors"][0]


@pytest.mark.parametrize("lowest", [0, 1])  # with NUL bytes, and without
def test_random_bytes(grade_folder, write_submission, lowest):
    import random

    rng = random.Random(4)
    data = bytes(rng.randrange(lowest, 256) for _ in range(3000))
    a = _only(grade_folder(write_submission({"blinn_phong": (VERT, data)}), "blinn_phong"))
    _assert_clean_failure(a, "compile_error")
    assert any("shader.frag" in e and ("not a text file" in e or "not UTF-8" in e) for e in a["errors"]), a["errors"]


def test_empty_files(grade_folder, write_submission):
    a = _only(grade_folder(write_submission({"blinn_phong": (b"", b"  \n")}), "blinn_phong"))
    _assert_clean_failure(a, "compile_error")
    assert any("shader.vert" in e and "empty" in e for e in a["errors"])
    assert any("shader.frag" in e and "only whitespace" in e for e in a["errors"])  # "  \n" is blank, not empty


def test_missing_file(grade_folder, write_submission):
    a = _only(grade_folder(write_submission({"blinn_phong": (VERT, None)}), "blinn_phong"))
    _assert_clean_failure(a, "missing")
    assert "shader.frag" in a["errors"][0] and "missing" in a["errors"][0]


@pytest.mark.parametrize("target", ["/etc/passwd", "../../outside.frag"])
def test_symbolic_link_is_never_followed(grade_folder, write_submission, tmp_path, target):
    secret = "root:x:0:0:SECRET-CONTENTS"
    (tmp_path / "outside.frag").write_text(secret + "\n" + FRAG)
    root = write_submission({"blinn_phong": (VERT, None)})
    os.symlink(target, root / "blinn_phong" / "shader.frag")
    doc = grade_folder(root, "blinn_phong")
    a = _only(doc)
    _assert_clean_failure(a, "missing")
    assert "symbolic link" in a["errors"][0]
    text = _text(doc)
    assert "SECRET" not in text and "root:x:" not in text


def test_uniform_of_the_wrong_type_is_named(grade_folder, write_submission):
    frag = FRAG.replace("uniform vec4 Ka, Kd, Ks;", "uniform vec3 Ka;\nuniform vec4 Kd, Ks;").replace(
        "Ka * Ia", "vec4(Ka, 1.0) * Ia")
    a = _only(grade_folder(write_submission({"blinn_phong": (VERT, frag)}), "blinn_phong"))
    _assert_clean_failure(a, "compile_error")
    assert any("'Ka'" in e and "vec3" in e and "vec4" in e for e in a["errors"]), a["errors"]


def test_no_main(grade_folder, write_submission):
    frag = FRAG.replace("void main()", "void shade()")
    a = _only(grade_folder(write_submission({"blinn_phong": (VERT, frag)}), "blinn_phong"))
    _assert_clean_failure(a, "compile_error")
    assert "main" in " ".join(a["errors"])


def test_unsupported_version(grade_folder, write_submission):
    frag = FRAG.replace("#version 330 core", "#version 450 core")
    a = _only(grade_folder(write_submission({"blinn_phong": (VERT, frag)}), "blinn_phong"))
    _assert_clean_failure(a, "compile_error")
    assert "shader.frag:1" in a["errors"][0] and "unsupported" in a["errors"][0] and "330" in a["errors"][0]


def test_discarding_everything_fails_every_scene(grade_folder, write_submission):
    frag = FRAG.replace("vec4 lpos", "discard;\n    vec4 lpos")
    a = _only(grade_folder(write_submission({"blinn_phong": (VERT, frag)}), "blinn_phong"))
    _assert_clean_failure(a, "failed")
    assert all(not s["passed"] and s["failing_fraction"] > 0.5 for s in a["scenes"])


def test_non_utf8_byte_in_a_comment_passes(grade_folder, write_submission):
    frag = FRAG.encode().replace(b"// Reference fragment shader", b"// R\xe9f\xe9rence fragment shader (Andr\xe9)")
    assert b"\xe9" in frag
    a = _only(grade_folder(write_submission({"blinn_phong": (VERT, frag)}), "blinn_phong"))
    assert a["passed"], a
    assert a["status"] == "passed"


def test_cli_macro_bomb_is_a_graded_failure(tmp_path):
    """Through the real console entry point: exit 1, a JSON document, no traceback."""
    folder = copy_solution("blinn_phong", tmp_path / "sub" / "blinn_phong")
    (folder / "shader.frag").write_text(macro_bomb())
    out = tmp_path / "result.json"
    proc = run_cli("check", tmp_path / "sub", "--timeout", "3", "--json", out, timeout=120)
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stdout + proc.stderr
    doc = json.loads(out.read_text())
    assert doc["assignments"][0]["status"] == "timed_out"


def test_worker_limits_are_applied_and_fit(worker, grade_folder, write_submission):
    """The worker runs under the documented address-space limit, without core files, and a
    whole assignment stays well inside it (docs/security.md: 0.96 GB measured on 2 threads)."""
    from grader.sandbox import DEFAULT_MEMORY_LIMIT_MB

    assert _only(grade_folder(write_submission({"blinn_phong": (VERT, FRAG)}), "blinn_phong"))["passed"]
    proc = f"/proc/{worker.pid}"
    if not os.path.exists(proc):
        pytest.skip("no /proc on this system")
    limits = {line[:26].strip(): line[26:].split() for line in open(f"{proc}/limits").read().splitlines()[1:]}
    assert int(limits["Max address space"][0]) == DEFAULT_MEMORY_LIMIT_MB * 1024 * 1024
    assert limits["Max core file size"][0] == "0"
    status = dict(line.split(":", 1) for line in open(f"{proc}/status").read().splitlines() if ":" in line)
    peak_mb = int(status["VmPeak"].split()[0]) / 1024
    assert peak_mb < 0.75 * DEFAULT_MEMORY_LIMIT_MB, peak_mb
