"""The documentation stands alone: a short README with a two-command Quick start, and no
reference to anything outside the repository (no "SPEC", no absolute paths, relative links
that resolve inside the tree)."""

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
SHIPPED_TEXT = [
    *DOCS,
    *sorted((ROOT / "src").rglob("*.py")),
    *sorted((ROOT / "src").rglob("*.yaml")),
    *sorted((ROOT / "models").glob("*.md")),  # shipped as package data
    *sorted((ROOT / "notebooks").glob("*.ipynb")),
]
# pages other issues write; drop an entry once its page is in the tree
PENDING: set = set()


def test_readme_is_at_most_8_kb():
    assert (ROOT / "README.md").stat().st_size <= 8 * 1024


def test_the_scheduled_strategys_page_is_at_most_6_kb():
    """The law, its derivation and its limits on one page of at most 6 KiB."""
    assert len((ROOT / "docs" / "scheduled.md").read_bytes()) <= 6 * 1024


def test_quick_start_is_one_block_of_exactly_two_commands():
    text = (ROOT / "README.md").read_text()
    section = text.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```[^\n]*\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 1
    commands = [line for line in blocks[0].splitlines() if line.strip()]
    assert len(commands) == 2, commands
    assert "drake-admittance simulate" in commands[0] and "pytest" in commands[1]


@pytest.mark.parametrize("path", SHIPPED_TEXT, ids=lambda p: str(p.relative_to(ROOT)))
def test_nothing_shipped_cites_the_internal_spec_or_outside_files(path):
    text = path.read_text()
    assert not re.search(r"\bSPEC\b", text), "cite docs/design.md instead"
    assert "/work/" not in text


#: a Markdown link's target: (path, fragment), either may be empty
LINK = re.compile(r"\]\(([^)\s#]*)(?:#([^)]*))?\)")


@pytest.mark.parametrize("path", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve_inside_the_repository(path):
    for target, _ in LINK.findall(path.read_text()):
        if not target:
            continue
        assert not target.startswith(("http:", "https:", "file:", "/")), target
        resolved = (path.parent / target).resolve()
        assert resolved.is_relative_to(ROOT), target
        assert resolved.exists() or resolved in PENDING, target


def _heading_anchors(text):
    """The anchors a Markdown renderer gives a page's headings (GitHub's rule: lower case,
    punctuation other than ``-`` and ``_`` dropped, spaces to hyphens)."""
    anchors = set()
    for heading in re.findall(r"^#{1,6}\s+(.+?)\s*$", text, flags=re.M):
        slug = re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")
        anchors.add(slug)
    return anchors


@pytest.mark.parametrize("path", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_link_fragments_name_a_heading_of_their_page(path):
    for target, fragment in LINK.findall(path.read_text()):
        page = (path.parent / target).resolve() if target else path
        if not fragment or page.suffix != ".md" or not page.exists():
            continue
        assert fragment in _heading_anchors(page.read_text()), f"{target}#{fragment}"


def test_heading_anchors_follow_the_renderers_rule():
    text = "# The trade-off: early detection\n## `robust`'s limits\n"
    assert _heading_anchors(text) == {"the-trade-off-early-detection", "robusts-limits"}
