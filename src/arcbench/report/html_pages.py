"""The HTML report's result pages: every table as a table, every figure as its image, each with
its caption, the rule, code fingerprint and parameters of the job that made it, and its
rendered lineage (`arcbench prov`).

Snakemake's report shows a CSV only as a download, so each result is given to it as one
self-contained HTML page (no external files: the figure is inlined as a data URI), which the
report embeds. Pages are built from the artifacts and their run records in the store, so a page
says exactly what `arcbench prov` says of the same file.
"""

from __future__ import annotations

import base64
import csv
import html
import io
import json
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import jinja2

from arcbench.infra.lineage import format_tree, lineage
from arcbench.infra.records import Records
from arcbench.infra.store import Store

STYLE = """
body { font-family: sans-serif; margin: 1.5em; color: #222; }
table.arc { border-collapse: collapse; font-size: 13px; }
table.arc th, table.arc td { border: 1px solid #bbb; padding: 3px 6px; text-align: right; white-space: nowrap; }
table.arc th { background: #eee; position: sticky; top: 0; }
table.arc td:first-child, table.arc th:first-child { text-align: left; }
.caption { max-width: 60em; margin-bottom: 1em; }
pre { background: #f6f6f6; padding: 0.6em; font-size: 12px; overflow-x: auto; }
img.figure { max-width: 100%; border: 1px solid #ddd; }
"""


def table_html(csv_bytes: bytes) -> str:
    """A CSV's rows as an HTML table (every column, values as written)."""
    rows = list(csv.reader(io.StringIO(csv_bytes.decode())))
    if not rows:
        return '<table class="arc"></table>'
    head = "".join(f"<th>{html.escape(c)}</th>" for c in rows[0])
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in rows[1:]
    )
    return f'<table class="arc" data-rows="{len(rows) - 1}"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def _inline(text: str) -> str:
    """Escaped text with `code` spans as <code>."""
    parts = html.escape(text).split("`")
    return "".join(f"<code>{p}</code>" if i % 2 else p for i, p in enumerate(parts))


def summary_html(markdown: bytes) -> str:
    """`results/summary.md` as HTML: its headings, bullet lists, pipe tables and paragraphs
    (the subset `arcbench.report.summary` writes; no Markdown library is needed for it)."""
    out, table, items = [], [], []

    def flush() -> None:
        if items:
            out.append("<ul>" + "".join(f"<li>{_inline(i)}</li>" for i in items) + "</ul>")
            items.clear()
        if table:
            cells = [[c.strip() for c in row.strip("|").split("|")] for row in table]
            rows = [r for r in cells[1:] if not all(set(c) <= set("-: ") for c in r)]
            head = "".join(f"<th>{_inline(c)}</th>" for c in cells[0])
            body = "".join(
                "<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in row) + "</tr>" for row in rows
            )
            out.append(
                f'<table class="arc"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'
            )
            table.clear()

    for line in markdown.decode().splitlines():
        if line.startswith("|"):
            table.append(line)
            continue
        flush()
        if line.startswith("#"):
            level = min(len(line) - len(line.lstrip("#")) + 1, 6)  # the page's h2 is the title
            out.append(f"<h{level}>{_inline(line.lstrip('#').strip())}</h{level}>")
        elif line.startswith("- "):
            items.append(line[2:])
        elif line.strip():
            out.append(f"<p>{_inline(line)}</p>")
    flush()
    return f'<div class="summary">{"".join(out)}</div>'


def figure_html(png: bytes, alt: str) -> str:
    """A PNG inlined as a data URI, so the page needs no other file."""
    data = base64.b64encode(png).decode()
    return f'<img class="figure" alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'


def provenance(store: Store, path: str) -> dict[str, Any]:
    """The producing job's rule, wildcards, code fingerprint and params, and the lineage text:
    the record `lineage` picks for the file (one choice of record, not a second copy of it)."""
    tree = lineage(store, path)
    record = Records(store).load(tree["job"]["record"])
    params = {k: v for k, v in record["params"].items() if k != "code"}
    return {
        "rule": record["rule"],
        "wildcards": record["wildcards"],
        "code": record["code"],
        "params": params,
        "lineage": format_tree(tree),
    }


def page(title: str, caption: str, body: str, path: str, prov: dict[str, Any]) -> bytes:
    """One result page: title, caption, the result, then where it came from."""
    params = json.dumps(prov["params"], indent=1, sort_keys=True, default=str)
    wildcards = " ".join(f"{k}={v}" for k, v in prov["wildcards"].items()) or "-"
    text = f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{html.escape(title)}</title><style>{STYLE}</style></head>
<body>
<h2>{html.escape(title)}</h2>
<div class="caption">{html.escape(caption)}</div>
<p><code>{html.escape(path)}</code> - <a href="#lineage">lineage (arcbench prov)</a></p>
<div class="result">{body}</div>
<h3>Made by</h3>
<p>rule <code class="rule">{html.escape(prov["rule"])}</code> [{html.escape(wildcards)}],
code <code>{html.escape(str(prov["code"]))}</code></p>
<details><summary>parameters</summary><pre>{html.escape(params)}</pre></details>
<h3 id="lineage">Lineage (<code>arcbench prov {html.escape(path)}</code>)</h3>
<pre class="lineage">{html.escape(prov["lineage"])}</pre>
</body></html>
"""
    return text.encode()


def caption_text(rst: Path, runs: dict[str, str]) -> str:
    """The caption file rendered as Snakemake's report renders it (Jinja2, the rule's params as
    `snakemake.params`: `runs` holds each page's run note, arcbench.report.run_notes), with rst
    emphasis markers dropped (the page shows plain text)."""
    context = SimpleNamespace(params=SimpleNamespace(runs=runs))
    text = jinja2.Template(rst.read_text(), undefined=jinja2.StrictUndefined).render(
        snakemake=context
    )
    return " ".join(text.replace("**", "").replace("``", "").split())
