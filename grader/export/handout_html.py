"""A generated handout (assignments/<name>.md, grader/handout.py) as HTML, for a PrairieLearn question.

The handouts use a small Markdown subset, the one grader/handout.py writes: ``#`` headings, paragraphs,
``-`` lists (an indented line continues an item), pipe tables, fenced code, images, and inline
``code``, ``**bold**`` and ``*italics*``. Everything else is text. All text is escaped, and so are
``{`` and ``$``: question.html is a Mustache template and PrairieLearn typesets ``$...$`` as maths.
Images are handed to ``image(src)``, which returns the URL to show (or None: the alt text is shown).
"""

from __future__ import annotations

import html
import re
from collections.abc import Callable

_INLINE = re.compile(r"`([^`]+)`|\*\*([^*]+)\*\*|\*([^*\s][^*]*)\*")
_IMAGE = re.compile(r"^!\[([^\]]*)\]\(([^)\s]+)\)\s*$")


def escape(text: str) -> str:
    """HTML-escaped, with Mustache's braces and MathJax's dollar as character references."""
    return html.escape(text, quote=True).replace("{", "&#123;").replace("}", "&#125;").replace("$", "&#36;")


def inline(text: str) -> str:
    out, at = [], 0
    for m in _INLINE.finditer(text):
        out.append(escape(text[at:m.start()]))
        code, bold, italic = m.groups()
        out.append(f"<code>{escape(code)}</code>" if code is not None else
                   f"<strong>{escape(bold)}</strong>" if bold is not None else f"<em>{escape(italic)}</em>")
        at = m.end()
    out.append(escape(text[at:]))
    return "".join(out)


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def to_html(markdown: str, image: Callable[[str], str | None] = lambda src: None, shift: int = 1,
            skip_sections: tuple[str, ...] = ()) -> str:
    """The handout as HTML; headings move down ``shift`` levels (the question has its own title); a ``##``
    section whose title is in ``skip_sections`` is left out."""
    lines = markdown.replace("\r\n", "\n").split("\n")
    out: list[str] = []
    i = 0
    skipping = False
    paragraph: list[str] = []

    def flush() -> None:
        if paragraph:
            out.append(f"<p>{inline(' '.join(paragraph))}</p>")
            paragraph.clear()

    while i < len(lines):
        line = lines[i]
        heading = re.match(r"^(#{1,6})\s+(.*)$", line)
        if heading and len(heading.group(1)) <= 2:
            skipping = heading.group(2).strip() in skip_sections
        if skipping:
            i += 1
            continue
        stripped = line.strip()
        if heading:
            flush()
            level = min(6, len(heading.group(1)) + shift)
            out.append(f"<h{level}>{inline(heading.group(2).strip())}</h{level}>")
        elif stripped.startswith("<!--"):
            flush()
            while i < len(lines) and "-->" not in lines[i]:
                i += 1
        elif stripped.startswith("```"):
            flush()
            code = []
            i += 1
            while i < len(lines) and not lines[i].strip().startswith("```"):
                code.append(lines[i])
                i += 1
            out.append(f"<pre><code>{escape(chr(10).join(code))}</code></pre>")
        elif _IMAGE.match(stripped):
            flush()
            alt, src = _IMAGE.match(stripped).groups()  # type: ignore[union-attr]
            url = image(src)
            # the URL is the caller's (a Mustache variable PrairieLearn fills in): HTML-escaped only
            out.append(f'<p><img src="{html.escape(url, quote=True)}" alt="{escape(alt)}"></p>' if url else
                       f"<p><em>{escape(alt)}</em></p>")
        elif stripped.startswith("|") and i + 1 < len(lines) and re.match(r"^\|[\s:|-]+\|$", lines[i + 1].strip()):
            flush()
            head = _cells(line)
            rows = []
            i += 2
            while i < len(lines) and lines[i].strip().startswith("|"):
                rows.append(_cells(lines[i]))
                i += 1
            out.append("<table class=\"table table-sm\"><thead><tr>" + "".join(f"<th>{inline(c)}</th>" for c in head)
                       + "</tr></thead><tbody>" + "".join("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in r)
                                                        + "</tr>" for r in rows) + "</tbody></table>")
            continue
        elif stripped.startswith("- "):
            flush()
            items: list[str] = []
            while i < len(lines) and (lines[i].strip().startswith("- ") or (
                    items and lines[i].startswith("  ") and lines[i].strip())):
                if lines[i].strip().startswith("- "):
                    items.append(lines[i].strip()[2:])
                else:
                    items[-1] += " " + lines[i].strip()
                i += 1
            out.append("<ul>" + "".join(f"<li>{inline(item)}</li>" for item in items) + "</ul>")
            continue
        elif not stripped:
            flush()
        else:
            paragraph.append(stripped)
        i += 1
    flush()
    return "\n".join(out) + "\n"
