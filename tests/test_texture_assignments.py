"""The normal-mapping and environment-mapping assignments beyond the corpus: their textures are what
scripts/make_textures.py makes, a mistake written differently from the corpus still gets the right hint,
and ``grader stress`` bounds the environment model's output by the cube map's brightest texel."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest
from PIL import Image

from conftest import COURSE, ROOT, solution
from grader.lighting import model
from grader.stress.command import stress_folder

SCRIPT = ROOT / "scripts" / "make_textures.py"
TEXTURES = ROOT / "assignments" / "textures"


def _script():
    spec = importlib.util.spec_from_file_location("make_textures", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _png(path):
    return np.asarray(Image.open(path).convert("RGB"))


def test_committed_textures_are_what_the_script_makes():
    m = _script()
    made = {
        "bump_mapping/bricks_normal.png": m.bricks_normal(),
        "bump_mapping/domes_sphere.png": m.domes_normal(256, 128, 16, 8),
        "bump_mapping/domes_torus.png": m.domes_normal(256, 96, 16, 6),
        "bump_mapping/ripples_normal.png": m.ripples_normal(),
        **{f"environment_map/room/{f}.png": m.room_face(f) for f in ("px", "nx", "py", "ny", "pz", "nz")},
    }
    for rel, rgb in made.items():
        expected = np.round(np.clip(rgb, 0.0, 1.0) * 255.0).astype(np.uint8)
        assert np.array_equal(_png(TEXTURES / rel), expected), f"{rel}: run scripts/make_textures.py"
    # every texture an assignment reads is one of them
    used = set()
    for name in ("bump_mapping", "environment_map"):
        for scene in COURSE.load(name).scenes:
            used |= {t.source for _, t in scene.textures if t.source.startswith("file")}
    assert used == {f"file textures/{rel}" for rel in made if rel.startswith("bump_mapping")}


def test_normal_maps_hold_unit_vectors():
    """What the maps store is a normal (the 8-bit rounding aside); only the filter's blends are short."""
    for path in sorted((TEXTURES / "bump_mapping").glob("*.png")):
        n = _png(path) / 255.0 * 2.0 - 1.0
        length = np.linalg.norm(n, axis=-1)
        assert np.abs(length - 1.0).max() < 0.012, path.name
        assert (n[..., 2] > 0.3).all(), path.name  # every normal leans less than 73 degrees off the surface's


def test_room_faces_agree_at_their_shared_edges():
    """Each face was coloured by the direction its texels look along, so neighbouring faces meet without a seam."""
    m = _script()
    faces = {f: m.room_face(f) for f in ("px", "nx", "py", "ny", "pz", "nz")}
    # +x's column s = -1 (its left edge) looks along +z, as +z's column s = +1 (its right edge) does
    left_of_px, right_of_pz = faces["px"][:, 0], faces["pz"][:, -1]
    assert np.abs(left_of_px - right_of_pz).max() < 0.08


def _write(tmp_path, name, vert, frag):
    folder = tmp_path / name
    folder.mkdir(parents=True)
    (folder / "shader.vert").write_text(vert)
    (folder / "shader.frag").write_text(frag)
    return tmp_path


BITANGENT = "looks like the bitangent points the wrong way"
INCIDENT = "looks like reflect() got the wrong incident vector"


@pytest.mark.parametrize("assignment,old,new,hint", [
    # a DirectX-style normal map (green flipped): the bumps lean the other way along v, as with B reversed
    ("bump_mapping", "vec3 m = texture(normal_map, uv).rgb * 2.0 - 1.0;",
     "vec3 m = texture(normal_map, uv).rgb * 2.0 - 1.0;\n    m.y = -m.y;", BITANGENT),
    # the incident ray written out the wrong way: reflect(normalize(p - eye)...) with p and eye swapped
    ("environment_map", "vec3 r = reflect(-v, n);", "vec3 r = reflect(normalize(camera_position - wpos), n);",
     INCIDENT),
])
def test_a_mistake_written_differently_gets_its_hint(grade_folder, tmp_path, assignment, old, new, hint):
    vert, frag = solution(assignment)
    assert old in frag
    doc = grade_folder(_write(tmp_path, assignment, vert, frag.replace(old, new)), assignment)["assignments"][0]
    failed = [s for s in doc["scenes"] if not s["passed"]]
    assert len(failed) >= 5
    hints = [(s["hint"] or {}).get("text") for s in failed]  # the scene's structured hint (grader/diagnosis.py)
    assert all(h is None or h.startswith(hint) for h in hints), hints  # never a wrong one
    assert sum(h is not None for h in hints) >= 5, hints


def test_environment_bound_is_the_mix_of_the_terms_and_the_brightest_texel():
    scene = COURSE.load("environment_map").scene("smooth_cube_room")
    m, li = scene.material, scene.lights[0]
    rho = dict(m.extra)["reflectivity"]
    terms = (np.multiply(m.Ka, li.Ia) + np.multiply(m.Kd, li.Id) + np.multiply(m.Ks, li.Is))[:3]
    (_, cube), = scene.textures
    sky = cube.pixels[..., :3].reshape(-1, 3).max(axis=0) / 255.0
    assert np.allclose(model("environment_map").brightest(scene), (1 - rho) * terms + rho * sky)


def test_stress_flags_a_reflection_added_instead_of_mixed(worker, tmp_path):
    vert, frag = solution("environment_map")
    old = "fragColor = vec4(mix(phong, reflection, reflectivity), 1.0);"
    assert old in frag
    folder = _write(tmp_path, "added", vert, frag.replace(old, "fragColor = vec4(phong + reflectivity * reflection, 1.0);"))
    doc = stress_folder(folder / "added", "environment_map", COURSE, worker=worker)
    assert any(f["kind"] == "out_of_range" and "brightest" in f["message"] for f in doc["findings"]), doc["findings"][:3]
