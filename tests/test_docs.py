"""The README and docs/ are for users: every relative link resolves (to a file, and to a
heading where it names one), and no page carries development history - commit hashes or dates
(measured numbers come from the workflow, `make bench` or `arcbench estimate`)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from conftest import REPO

PAGES = [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md"))]
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
COMMIT = re.compile(r"\b(?=[0-9a-f]*[a-f])[0-9a-f]{7,40}\b", re.IGNORECASE)
ISO_DATE = re.compile(r"\b\d{4}-\d{2}-\d{2}\b")
FENCE = re.compile(r"```.*?```", re.DOTALL)


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(page: Path) -> set[str]:
    text = FENCE.sub("", page.read_text())
    return {slug(m) for m in re.findall(r"^#+ (.+)$", text, re.MULTILINE)}


def _name(page: Path) -> str:
    return str(page.relative_to(REPO))


@pytest.mark.parametrize("page", PAGES, ids=_name)
def test_relative_links_resolve(page: Path) -> None:
    broken = []
    for target in LINK.findall(FENCE.sub("", page.read_text())):
        if re.match(r"[a-z]+:", target):
            continue  # http(s), mailto: not checked offline
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            broken.append(
                f"{target} (no {dest.relative_to(REPO) if dest.is_relative_to(REPO) else dest})"
            )
        elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
            broken.append(f"{target} (no heading #{anchor} in {dest.name})")
    assert not broken, f"{_name(page)}: broken links: {broken}"


@pytest.mark.parametrize("page", PAGES, ids=_name)
def test_no_commit_hashes_or_dates(page: Path) -> None:
    text = page.read_text()
    found = COMMIT.findall(text) + ISO_DATE.findall(text)
    assert not found, f"{_name(page)}: development history in user docs: {found}"


def test_readme_is_short() -> None:
    lines = (REPO / "README.md").read_text().count("\n")
    assert lines <= 250, f"README.md has {lines} lines (at most 250)"


def test_the_checks_catch_what_they_look_for(tmp_path: Path) -> None:
    page = tmp_path / "p.md"
    page.write_text(
        "# A title\n\nsee [x](missing.md) at 1a2b3c4d on 2026-01-02 and [y](#a-title)\n"
    )
    assert COMMIT.findall(page.read_text()) == ["1a2b3c4d"]
    assert ISO_DATE.findall(page.read_text()) == ["2026-01-02"]
    assert anchors(page) == {"a-title"} and slug("The `store`, and gc!") == "the-store-and-gc"
