"""Driver logs mapped onto the student's own file and line; source checks (no GL needed)."""

from __future__ import annotations

import pytest

from grader import glsl


def test_mesa_format():
    log = "0:16(2): error: syntax error, unexpected IDENTIFIER\n0:20(5): warning: `x' used uninitialized"
    d = glsl.driver_messages(log, "shader.frag")
    assert [(x.line, x.column, x.severity) for x in d] == [(16, 2, "error"), (20, 5, "warning")]
    assert str(d[0]) == "shader.frag:16: syntax error, unexpected IDENTIFIER"


def test_nvidia_format():
    log = "0(16) : error C0000: syntax error, unexpected '}' at token \"}\"\n0(3) : warning C7022: unrecognized profile"
    d = glsl.driver_messages(log, "shader.frag")
    assert [(x.line, x.severity) for x in d] == [(16, "error"), (3, "warning")]
    assert d[0].message.startswith("syntax error")


def test_offset_of_prepended_lines_is_removed():
    d = glsl.driver_messages("0:19(1): error: boom", "shader.vert", line_offset=3)
    assert d[0].line == 16


def test_unknown_format_is_kept_verbatim():
    d = glsl.driver_messages("something odd happened", "shader.frag")
    assert d[0].line is None and "something odd happened" in str(d[0])


@pytest.mark.parametrize("header,ok", [
    ("#version 330 core", True), ("#version 330", True), ("  #  version   330   core  ", True),
    ("// a comment first\n#version 330 core", True), ("/* a block\n comment */ #version 330 core", True),
    ("\ufeff#version 330 core", True),
    ("#version 460 core", False), ("#version 330 compatibility", False), ("#version 300 es", False),
    ("void main() {}", False),
])
def test_version_line(header, ok):
    data = f"{header}\nvoid main() {{}}\n".encode()
    if ok:
        text, warnings = glsl.prepare_source(data, "shader.frag")
        assert "void main" in text
    else:
        with pytest.raises(glsl.SourceError) as e:
            glsl.prepare_source(data, "shader.frag")
        assert "#version 330 core" in str(e.value)
        assert str(e.value).startswith("shader.frag:")


def test_non_ascii_in_a_comment_is_fine_and_outside_is_an_error():
    text, _ = glsl.prepare_source("#version 330 core\n// Schöne Grüße\nvoid main() {}\n".encode("latin-1"),
                                  "shader.frag")
    assert "void main" in text and all(ord(c) < 128 for c in text)
    with pytest.raises(glsl.SourceError) as e:
        glsl.prepare_source("#version 330 core\nfloat größe = 1.0;\n".encode(), "shader.frag")
    assert "shader.frag:2:" in str(e.value)


@pytest.mark.parametrize("data,words", [
    (b"", "empty"), (b"   \n\n", "empty"), (b"#version 330 core\n\x00\x01\x02", "NUL"),
    (bytes(range(128, 256)) * 64, "not UTF-8"), (b"x" * (glsl.MAX_SOURCE_BYTES + 1), "limit"),
])
def test_unusable_files(data, words):
    with pytest.raises(glsl.SourceError) as e:
        glsl.prepare_source(data, "shader.vert")
    assert words in str(e.value)
