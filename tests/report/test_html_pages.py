"""The report's result pages: a table's rows as an HTML table (escaped, every column), a figure
inlined, and the page naming its rule, code and lineage; every page has a section and a
caption file."""

from __future__ import annotations

from pathlib import Path

from arcbench.report import html_pages
from arcbench.report.sections import PAGES

REPO = Path(__file__).parents[2]


def test_a_table_is_rendered_row_by_row_and_escaped() -> None:
    out = html_pages.table_html(b'env,model\npusht,"a <b> & c"\nwall,x\n')
    assert 'data-rows="2"' in out and out.count("<tr>") == 3
    assert "<td>a &lt;b&gt; &amp; c</td>" in out and "<th>env</th>" in out


def test_a_page_holds_result_caption_rule_code_and_lineage() -> None:
    prov = {"rule": "masking", "wildcards": {}, "code": "abc", "params": {"x": 1},
            "lineage": "results/tables/masking.csv\n   <- rule masking"}  # fmt: skip
    body = html_pages.figure_html(b"\x89PNG", "fig")
    text = html_pages.page("masking (table)", "Table 6.", body, "results/t.csv", prov).decode()
    assert 'src="data:image/png;base64,iVBORw==' in text
    assert '<code class="rule">masking</code>' in text and "abc" in text
    assert '<a href="#lineage">' in text and '<pre class="lineage">' in text


def test_every_page_has_a_caption_file_and_a_unique_name() -> None:
    names = [p.page for p in PAGES]
    assert len(names) == len(set(names))
    runs = {page.page: f"This run ({page.page})." for page in PAGES}
    for page in PAGES:
        caption = html_pages.caption_text(REPO / "workflow" / "report" / f"{page.page}.rst", runs)
        assert caption.startswith(f"This run ({page.page}). ")  # the run's counts come first
        assert "{{" not in caption and "**" not in caption
