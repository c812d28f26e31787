"""texture_mapping and toon_ramp: their textures are what their script makes, what their handouts promise,
their hint stores, and their oracle models."""

from __future__ import annotations

import dataclasses
import importlib.util
import json

import numpy as np
import pytest
from PIL import Image

from conftest import COURSE, ROOT
from grader import oracle, sampling
from grader.handout import render_handout
from grader.textures import Texture

TEXTURED = ("texture_mapping", "toon_ramp")
SCRIPT = ROOT / "scripts" / "make_texture_mapping_textures.py"


def test_committed_textures_are_what_the_script_makes(tmp_path, monkeypatch):
    spec = importlib.util.spec_from_file_location("make_texture_mapping_textures", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setattr(module, "OUT", tmp_path)
    module.main()
    made = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.png"))
    assert len(made) == 5
    for rel in made:
        committed = np.asarray(Image.open(ROOT / "assignments" / "textures" / rel))
        assert np.array_equal(np.asarray(Image.open(tmp_path / rel)), committed), f"{rel}: run {SCRIPT.name}"
    # every PNG the two assignments read is one of them
    used = {t.source for name in TEXTURED for scene in COURSE.load(name).scenes for _, t in scene.textures
            if t.source.startswith("file")}
    assert used == {f"file textures/{rel}" for rel in made}


@pytest.mark.parametrize("assignment", TEXTURED)
def test_mistake_store_is_current(assignment):
    """Every stored hint render belongs to the scene as it is now (else: grader calibrate --write-mistakes)."""
    a = COURSE.load(assignment)
    entries = json.loads((COURSE.mistakes_dir / "manifest.json").read_text())["assignments"][assignment]
    hashes = {s.name: s.render_hash for s in a.scenes}
    for case, entry in entries.items():
        for name, where in entry["scenes"].items():
            assert hashes.get(name) == where["scene_hash"], f"{case}/{name} is stale"
            assert (COURSE.mistakes_dir / where["file"]).is_file()
    assert len(entries) >= 10


@pytest.mark.parametrize("assignment", TEXTURED)
def test_handout_says_which_textures_are_srgb_and_how_they_are_bound(assignment):
    a = COURSE.load(assignment)
    text = render_handout(a)
    for scene in a.scenes:
        if scene.hidden:
            continue
        section = text.split(f"### {scene.name} ")[1].split("### ")[0]
        for uniform, _, texture in scene.texture_bindings():
            line = next(ln for ln in section.splitlines() if ln.startswith(f"- `{uniform}`:"))
            assert ("**sRGB**: GL decodes it" in line) == texture.srgb, line
            assert ("nearest filtering" in line) == (texture.filter == "nearest"), line
            assert ("clamp to edge" in line) == (texture.wrap == "clamp"), line


def test_the_shipped_textures_are_what_the_handouts_say():
    tm, tr = COURSE.load("texture_mapping"), COURSE.load("toon_ramp")
    assert {t.srgb for s in tm.scenes for n, t in s.textures if n == "diffuse" and t.source.startswith("file")} == {True}
    assert all(not t.srgb for s in tm.scenes for n, t in s.textures if n == "specular")
    ramps = [t for s in tr.scenes for n, t in s.textures if n == "ramp"]
    assert ramps and all(t.filter == "nearest" and t.wrap == "clamp" and not t.mipmaps for t in ramps)
    # the PNG ramps' middle row differs from the others: a lookup off v = 0.5 shows
    for t in ramps:
        if t.source.startswith("file"):
            rows = t.pixels[:, :, :3].astype(int)
            assert len(rows) == 3 and (rows[1] != rows[0]).any() and (rows[1] != rows[2]).any()


def test_the_oracle_names_a_missing_texture():
    scene = COURSE.load("texture_mapping").scenes[0]
    without = dataclasses.replace(scene, textures=tuple((n, t) for n, t in scene.textures if n != "specular"))
    with pytest.raises(ValueError, match="texture named 'specular'"):
        oracle.render(without)


def test_a_ramp_band_edge_is_an_edge_and_a_texel_boundary_inside_a_band_is_not():
    """The toon label numbers ramp colours, not texels: only a change of colour is a jump."""
    pixels = np.zeros((1, 4, 4), np.uint8)
    pixels[0, :, 3] = 255
    pixels[0, 2:, 0] = 200  # texels 0, 1 one colour; 2, 3 another
    ramp = Texture("2d", pixels, wrap="clamp", filter="nearest")
    uv = np.array([[0.1, 0.5], [0.4, 0.5], [0.6, 0.5], [0.9, 0.5]])
    labels = sampling.texel_label(ramp, uv)
    assert labels[0] == labels[1] and labels[2] == labels[3] and labels[1] != labels[2]


def test_a_v_flip_written_differently_gets_the_v_flip_hint(grade_folder, write_submission):
    """Not the corpus file: the flip made in the vertex shader, as texcoord * (1, -1) + (0, 1)."""
    folder = ROOT / "reference" / "solutions" / "texture_mapping"
    vert = (folder / "shader.vert").read_text().replace("uv = texcoord;", "uv = texcoord * vec2(1.0, -1.0) + vec2(0.0, 1.0);")
    frag = (folder / "shader.frag").read_text()
    doc = grade_folder(write_submission({"texture_mapping": (vert, frag)}), "texture_mapping")["assignments"][0]
    failing = [s for s in doc["scenes"] if not s["passed"]]
    assert len(failing) >= 5
    hints = [s["message"].split("Hint:", 1)[1] for s in failing if "Hint:" in s["message"]]
    assert len(hints) >= 4 and all("v is flipped" in h for h in hints), hints
