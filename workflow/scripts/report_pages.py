"""The HTML report's result pages: each table's rows, figure's image or the summary's text, its
caption, and where it came from (rows and provenance: arcbench.report.html_pages)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from pathlib import Path

from arcbench.infra.job import job
from arcbench.report import html_pages

with job(snakemake) as j:
    for item in snakemake.params.pages:
        data = Path(item["source"]).read_bytes()
        if item["kind"] == "table":
            body = html_pages.table_html(data)
        elif item["kind"] == "figure":
            body = html_pages.figure_html(data, item["title"])
        else:
            body = html_pages.summary_html(data)
        caption = html_pages.caption_text(Path(item["caption"]), snakemake.params.runs)
        prov = html_pages.provenance(j.store, item["source"])
        page = html_pages.page(item["title"], caption, body, item["source"], prov)
        j.write_bytes(item["output"], page)
