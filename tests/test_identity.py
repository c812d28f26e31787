"""Identity from what was written: a scene's hash is its declared values, never its computed floats.

A hash that decides "stale", "cached" or "same submission" must be the same on every machine.
The computed uniforms are not: which CPU kernels numpy's BLAS picks moves their last bits (a
view matrix entry of -7.96e-17 on one CPU is 0.0 on another). So the matrix helpers are made
noisy here (one ulp either way, the signs of zeros flipped) and every hash, every stored
reference's key and every known-mistake render's key must stay the same; while any number
the YAML gives that decides a render must change its scene's hash, and one that does not
(points, thresholds) must not.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
import yaml

from conftest import ASSIGNMENTS, COURSE, ROOT
from grader import interface
from grader.course import model as scene_module
from grader.diagnosis import MistakeStore
from grader.refstore import ReferenceStore, reference_label
from grader.course.model import variant_names
from grader.course.parse import parse_assignment
from grader.course.yamlcheck import SceneError

ASSIGNMENTS_DIR = ROOT / "assignments"
# keys whose numbers decide the pass rule or the grade, not the image: they must not make a reference stale
NOT_RENDERED = {"points", "thresholds", "partial_credit", "pass"}


def _noisy(fn, rng):
    """``fn`` with one ulp of noise on every entry of its result and the sign of every zero flipped."""
    def wrapped(*args, **kwargs):
        raw = fn(*args, **kwargs)
        out = np.array(raw)
        if out.dtype.kind != "f":  # an integer (num_lights, frame.index): no float noise to have
            return raw
        step = np.where(rng.random(out.shape) < 0.5, -np.inf, np.inf)
        noisy = np.nextafter(out, step)
        return np.where(out == 0.0, np.copysign(0.0, -np.copysign(1.0, out)), noisy)
    return wrapped


def _make_noisy(monkeypatch, seed: int = 21) -> None:
    rng = np.random.default_rng(seed)
    for name in ("translation", "rotation", "look_at", "perspective", "scene_value", "light_field_value"):
        monkeypatch.setattr(scene_module, name, _noisy(getattr(scene_module, name), rng))
    monkeypatch.setattr(interface, "_inverse_transpose3", _noisy(interface._inverse_transpose3, rng))


@pytest.fixture
def noisy_matrices(monkeypatch):
    _make_noisy(monkeypatch)


def _hashes(name: str) -> dict:
    a = parse_assignment(ASSIGNMENTS_DIR / f"{name}.yaml")  # parsed afresh: a Scene caches its hash
    return {r.label: r.render_hash for s in a.scenes for r in s.renders}


def _uniform_bits(name: str) -> list:
    a = parse_assignment(ASSIGNMENTS_DIR / f"{name}.yaml")
    return [{k: np.asarray(v, np.float64).tobytes() for k, v in r.uniforms().items()}
            for s in a.scenes for r in s.renders]


def test_hashes_do_not_depend_on_computed_floats(monkeypatch):
    clean = {name: _hashes(name) for name in ASSIGNMENTS}
    clean_bits = {name: _uniform_bits(name) for name in ASSIGNMENTS}
    _make_noisy(monkeypatch)
    for name in ASSIGNMENTS:
        assert _uniform_bits(name) != clean_bits[name], f"{name}: the noise reached no uniform"
        assert _hashes(name) == clean[name], name


def test_stored_references_and_mistakes_stay_current_under_noise(noisy_matrices):
    """What `grader reference verify` and the hints decide: every stored image's key matches."""
    store = ReferenceStore(COURSE.images_dir, COURSE.solutions_dir)
    mistakes = MistakeStore(COURSE.mistakes_dir)
    stale, stale_mistakes = [], []
    for name in ASSIGNMENTS:
        a = parse_assignment(ASSIGNMENTS_DIR / f"{name}.yaml")
        cases = mistakes.manifest.get("assignments", {}).get(name, {})
        for render in (r for s in a.scenes for r in s.renders):
            for variant in (None, *variant_names(a)):
                if store.stored_entry(render, variant) is None:
                    stale.append(reference_label(render, variant))
            for case, entry in cases.items():
                where = entry.get("scenes", {}).get(render.label)
                if where and where.get("scene_hash") != render.render_hash:
                    stale_mistakes.append(f"{name}/{case}/{render.label}")
    assert not stale
    assert not stale_mistakes


def _numbers(node, path=()):
    """Every number in a YAML document: (path, value)."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _numbers(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _numbers(v, path + (i,))
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path, node


def _set(doc, path, value):
    for key in path[:-1]:
        doc = doc[key]
    doc[path[-1]] = value


def _drawn(a) -> dict:
    """What each render of an assignment draws, computed: the uploaded uniforms' bits, the mesh, the textures."""
    return {r.label: (sorted((k, np.asarray(v).tobytes()) for k, v in r.uniforms().items()), r.mesh.key(),
                      [t.digest for _, t in r.textures], r.resolution, r.msaa, r.background)
            for s in a.scenes for r in s.renders}


@pytest.mark.parametrize("name", ["blinn_phong", "moving_light", "texture_mapping", "multi_light"])
def test_every_number_that_draws_changes_the_hash(name):
    """Each number under scenes: (and defaults:) changed on its own: every render whose uniforms, mesh or
    textures it changes gets a new hash (a stale reference is never taken for a current one), and a
    number that decides only the grade (points, thresholds) changes no hash (a reference is never
    called stale for it)."""
    path = ASSIGNMENTS_DIR / f"{name}.yaml"
    text = path.read_text()
    doc = yaml.safe_load(text)
    original = parse_assignment(path)
    base, base_drawn = {r.label: r.render_hash for s in original.scenes for r in s.renders}, _drawn(original)
    drawn_changes = grade_only = 0
    for section in ("defaults", "scenes"):
        for where, value in _numbers(doc.get(section, {}), (section,)):
            edited = yaml.safe_load(text)
            _set(edited, where, value + 1 if isinstance(value, int) else value + 0.3125)
            try:
                a = parse_assignment(path, yaml.safe_dump(edited, sort_keys=False))
            except SceneError:
                continue  # outside the key's range (a light's w, a colour above 100): no scene to hash
            hashes, drawn = {r.label: r.render_hash for s in a.scenes for r in s.renders}, _drawn(a)
            changed = {k for k in hashes if hashes[k] != base.get(k)}
            key = ".".join(map(str, where))
            if any(k in NOT_RENDERED for k in where if isinstance(k, str)):
                assert not changed, f"{key} decides no image, yet changed the hash of {sorted(changed)}"
                grade_only += 1
                continue
            redrawn = {k for k in drawn if drawn[k] != base_drawn.get(k)}
            assert redrawn <= changed, f"{key} = {value} changed what {sorted(redrawn - changed)} draw(s), not the hash"
            drawn_changes += bool(redrawn)
    assert drawn_changes >= 20 and grade_only >= 1


def test_a_mesh_or_texture_file_changes_the_hash(tmp_path):
    """The files a scene reads are identified by their bytes."""
    import shutil

    course = tmp_path / "assignments"
    shutil.copytree(ASSIGNMENTS_DIR, course)
    before = {r.label: r.render_hash for s in parse_assignment(course / "texture_mapping.yaml").scenes
              for r in s.renders}
    pngs = sorted((course / "textures").rglob("*.png"))
    used = [p for p in pngs if p.relative_to(course).as_posix() in (course / "texture_mapping.yaml").read_text()]
    if used:
        data = bytearray(used[0].read_bytes())
        from PIL import Image

        with Image.open(used[0]) as im:
            im = im.convert("RGBA")
            px = im.load()
            r, g, b, a_ = px[0, 0]
            px[0, 0] = ((r + 1) % 256, g, b, a_)
            im.save(used[0])
        assert used[0].read_bytes() != bytes(data)
        after = {r.label: r.render_hash for s in parse_assignment(course / "texture_mapping.yaml").scenes
                 for r in s.renders}
        assert after != before
    obj = course / "models" / "trefoil.obj"
    before = _hashes_of(course / "blinn_phong.yaml")
    obj.write_text(obj.read_text() + "\n# an edit\n")
    after = _hashes_of(course / "blinn_phong.yaml")
    assert {k for k in before if before[k] != after[k]}  # the scenes that draw the trefoil


def _hashes_of(path):
    return {r.label: r.render_hash for s in parse_assignment(path).scenes for r in s.renders}


@pytest.mark.skipif(sys.platform != "linux", reason="OpenBLAS's kernel choice is an x86_64 Linux wheel's")
def test_verify_is_clean_with_another_cpu_kernel():
    """A real other machine, as far as numpy is concerned: OpenBLAS told to use other kernels gives other
    last bits (the references of three assignments read as stale that way before identity was declared)."""
    for coretype in ("Prescott", "Haswell"):
        env = dict(os.environ, OPENBLAS_CORETYPE=coretype)
        code = ("from grader.course import Course\n"
                "from grader.refstore import ReferenceStore, reference_label\n"
                "c = Course.builtin()\n"
                "s = ReferenceStore(c.images_dir, c.solutions_dir)\n"
                "for n in c.names():\n"
                "    a = c.load(n)\n"
                "    for r in (r for sc in a.scenes for r in sc.renders):\n"
                "        for v in (None, *(x.name for x in a.variants)):\n"
                "            if s.stored_entry(r, v) is None: print('STALE', reference_label(r, v))\n")
        proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120,
                              cwd=ROOT)
        assert proc.returncode == 0, proc.stderr
        assert "STALE" not in proc.stdout, (coretype, proc.stdout)


def test_a_students_hash_is_their_bytes_not_the_clock(tmp_path):
    """grader grade's "is this result current": a touched file is the same submission, an edited one is not."""
    from grader.grade.gradebook import HASH_FILE_LIMIT, student_hash

    folder = tmp_path / "alice" / "blinn_phong"
    folder.mkdir(parents=True)
    (folder / "shader.frag").write_text("void main() {}\n")
    (folder / "huge.bin").write_bytes(b"\0" * (HASH_FILE_LIMIT + 10))
    before = student_hash(tmp_path / "alice")
    for f in folder.iterdir():
        os.utime(f, (1_000_000_000, 1_000_000_000))
    assert student_hash(tmp_path / "alice") == before
    (folder / "shader.frag").write_text("void main() { }\n")
    assert student_hash(tmp_path / "alice") != before
