"""No broken relative link in README.md and docs/*.md.

Every markdown link `[text](target)` whose target is not a web address (http, https), a mail
address or an anchor in the same page (`#...`) must name a file or folder that exists, relative to
the markdown file that holds it (the anchor, if any, stripped). Paths that only a run produces
(report/, runs/) are written as code, not as links, so they are not checked here. Standard library
only; the repository root is found from this file's own path.
"""

from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote

ROOT = Path(__file__).resolve().parents[2]

# [text](target) or [text](target "title"); images ![alt](target) too. Not inside code.
LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
FENCE = re.compile(r"^\s*(```|~~~)")
INLINE_CODE = re.compile(r"`+[^`]*`+")
EXTERNAL = ("http://", "https://", "mailto:")


def markdown_files() -> list[Path]:
    files = [ROOT / "README.md"]
    files += sorted((ROOT / "docs").glob("*.md"))
    return [f for f in files if f.is_file()]


def links(text: str):
    """(line number, target) of every link outside fenced code blocks and inline code."""
    fenced = False
    for n, line in enumerate(text.splitlines(), 1):
        if FENCE.match(line):
            fenced = not fenced
            continue
        if fenced:
            continue
        for m in LINK.finditer(INLINE_CODE.sub("", line)):
            yield n, m.group(1)


def broken(md: Path, root: Path = ROOT) -> list[str]:
    bad = []
    for n, target in links(md.read_text(encoding="utf-8")):
        if target.startswith(EXTERNAL) or target.startswith("#"):
            continue
        path = unquote(target.split("#", 1)[0].split("?", 1)[0])
        if not path:
            continue
        if not (md.parent / path).exists():
            bad.append(f"{md.relative_to(root)}:{n}: {target}")
    return bad


def test_the_pages_exist():
    assert (ROOT / "README.md").is_file()
    assert list((ROOT / "docs").glob("*.md")), "docs/ holds no markdown page"


def test_no_broken_relative_link():
    bad = [b for md in markdown_files() for b in broken(md)]
    assert not bad, "broken links:\n" + "\n".join(bad)


def test_the_checker_sees_a_broken_link(tmp_path):
    md = tmp_path / "page.md"
    md.write_text("[ok](page.md) [anchor](#x) [web](https://example.org)\n"
                  "`[code](nowhere.md)`\n```\n[fenced](nowhere.md)\n```\n[bad](nowhere.md#part)\n")
    assert [t for _, t in links(md.read_text())] == ["page.md", "#x", "https://example.org", "nowhere.md#part"]
    assert broken(md, root=tmp_path) == ["page.md:6: nowhere.md#part"]
