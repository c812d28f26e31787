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
    (b"", "file is empty"), (b"   \n\n", "only whitespace"), (b"\t \r\n", "only whitespace"),
    (b"#version 330 core\n\x00\x01\x02", "NUL"),
    (bytes(range(128, 256)) * 64, "not UTF-8"), (b"x" * (glsl.MAX_SOURCE_BYTES + 1), "limit"),
])
def test_unusable_files(data, words):
    with pytest.raises(glsl.SourceError) as e:
        glsl.prepare_source(data, "shader.vert")
    assert words in str(e.value)
    assert data == b"" or "empty" not in str(e.value)  # a file of blanks is not an empty one


SOURCE = """#version 330 core
in vec3 epos;
uniform vec4 light_position, Ia;
uniform float shininess;
out vec4 fragColor;
vec3 shade(vec3 n, float k) { return n * k; }
void main()
{
    vec3 l = normalize(light_position.xyz - epos)
    fragColor = vec4(shade(l, shininess), 1.0);
}
"""


def test_a_missing_semicolon_is_data_on_the_diagnostic():
    """The line the message's text names is a field (the report highlights both), not words to read back."""
    log = "0:10(5): error: syntax error, unexpected IDENTIFIER, expecting ',' or ';'"
    [d] = glsl.driver_messages(log, "shader.frag", source=SOURCE)
    assert (d.line, d.related_line) == (10, 9)
    assert d.message.endswith("(is a ';' missing at the end of line 9?)")
    assert d.to_json()["related_line"] == 9
    [other] = glsl.driver_messages("0:10(5): error: `x' undeclared", "shader.frag", source=SOURCE)
    assert other.related_line is None and "related_line" not in other.to_json()


@pytest.mark.parametrize("log,suggestion", [
    ("0:9(14): error: no function with name 'normalise'", "'normalize'"),  # a built-in, British spelling
    ("0:10(16): error: no function with name 'shde'", "'shade'"),  # the file's own function
    ("0:9(14): error: `shinyness' undeclared", "'shininess'"),  # the file's own uniform
    ("0:9(14): error: `epso' undeclared", "'epos'"),  # two letters swapped
    ("0:9(14): error: `fragcolor' undeclared", "'fragColor'"),  # case only
    ("0:9(14): error: `gl_FragCorod' undeclared", "'gl_FragCoord'"),  # a built-in variable
    ("ERROR: 0:9: 'Normalize' : no matching overloaded function found", "'normalize'"),  # glslang's words
])
def test_did_you_mean_for_unknown_names(log, suggestion):
    [d] = glsl.driver_messages(log, "shader.frag", source=SOURCE)
    assert d.message.endswith(f"(did you mean {suggestion}?)"), d.message


@pytest.mark.parametrize("log", [
    "0:9(14): error: `lightpos' undeclared",  # nothing near: no guess
    "0:9(14): error: `q' undeclared",  # too short to guess
    "0:9(14): error: syntax error, unexpected IDENTIFIER",  # not about a name
])
def test_no_guess_where_nothing_is_near(log):
    [d] = glsl.driver_messages(log, "shader.frag", source=SOURCE)
    assert "did you mean" not in d.message


# --------------------------------------------------------------------------- GLSL 1.x: WebGL 1, 1.10, 1.20

@pytest.mark.parametrize("written, normalised", [
    ("100", "100"), ("100 es", "100"), ("110", "110"), ("120", "120"), ("300", "300 es"), ("330", "330 core"),
    ("330 compatibility", "330 compatibility"),
])
def test_the_legacy_versions_an_interface_may_accept(written, normalised):
    from grader.interface import normalise_version

    assert normalise_version(written) == normalised


@pytest.mark.parametrize("written, words", [
    ("120 core", "GLSL 120 has no profiles"), ("110 compatibility", "GLSL 110 has no profiles"),
    ("130", "GLSL 130 is not supported"), ("150", "GLSL 150 is not supported"), ("200 es", "GLSL ES 200"),
])
def test_versions_still_refused_say_why(written, words):
    from grader.interface import InterfaceError, normalise_version

    with pytest.raises(InterfaceError, match=words):
        normalise_version(written)


def test_the_context_each_version_needs():
    from grader.interface import context_profile

    assert [context_profile(v) for v in ("110", "120", "330 compatibility")] == ["compatibility"] * 3
    assert [context_profile(v) for v in ("100", "300 es", "330 core", "450 core")] == ["core"] * 4


WEBGL1 = b"// a WebGL 1 shader\nprecision mediump float;\nvoid main() { gl_FragColor = vec4(1.0); }\n"


def test_a_webgl1_shader_without_a_version_line_is_glsl_es_100_where_100_is_accepted():
    text, warnings = glsl.prepare_source(WEBGL1, "shader.frag", ("100",))
    assert text == WEBGL1.decode() and warnings == []  # the student's text, line for line
    assert glsl.source_version(text) == "100"
    driver = glsl.driver_source(text)
    assert driver == "#version 100\n#line 1\n" + text  # the driver reads GLSL ES 1.00, on the student's lines
    with pytest.raises(glsl.SourceError) as e:
        glsl.prepare_source(WEBGL1, "shader.frag", ("120",))
    assert str(e.value) == "shader.frag:2: the shader must start with '#version 120' (found 'precision mediump float;')"


@pytest.mark.parametrize("header, versions, error", [
    ("#version 100", ("100",), None), ("// WebGL 1\n#version 100", ("100",), None),
    ("#version 120", ("120",), None), ("#version 110", ("110", "120"), None),
    ("#version 110", ("120",), "shader.frag:1: unsupported '#version 110': this assignment uses '#version 120'"),
    ("#version 100 es", ("100",), "shader.frag:1: '#version 100 es' is no GLSL version line: GLSL ES 1.00 is "
                                  "written '#version 100'"),
    ("#version 120 compatibility", ("120",), "'#version 120 compatibility' is no GLSL version line"),
    ("#version 300 es", ("100",), "unsupported '#version 300 es': this assignment uses '#version 100'"),
    ("#version 100", ("300 es",), "unsupported '#version 100': this assignment uses '#version 300 es'"),
])
def test_legacy_version_lines(header, versions, error):
    data = f"{header}\nvoid main() {{}}\n".encode()
    if error is None:
        text, _ = glsl.prepare_source(data, "shader.frag", versions)
        assert glsl.driver_source(text) == text  # it has its own #version line
        return
    with pytest.raises(glsl.SourceError) as e:
        glsl.prepare_source(data, "shader.frag", versions)
    assert error in str(e.value)


def test_source_version_reads_what_the_driver_compiles():
    assert glsl.source_version("#version 330\n") == "330 core"
    assert glsl.source_version("/* c */ #version 120\n") == "120"
    assert glsl.source_version("#version 300 es\n") == "300 es"
    assert glsl.source_version("attribute vec3 a;\n#version 120\n") == "100"  # not the first directive
    assert glsl.first_use("// gl_Vertex\nvec4 p = gl_Vertex;\n", "gl_Vertex") == 2
    assert glsl.first_use("vec4 gl_Vertexes;\n", "gl_Vertex") is None
