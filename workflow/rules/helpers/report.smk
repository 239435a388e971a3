# Input helpers of the report stage's rule (report.smk).


def report_items():
    """(page, source file) of every report page whose table, figure or summary this run builds,
    in the paper's order (arcbench.report.sections)."""
    built = set(all_targets())
    items = []
    for page in PAGES:
        kind = {"table": "table_csv", "figure": "figure_png", "text": "summary"}[
            page.kind
        ]
        source = path(kind, **{page.kind: page.name})
        if source in built:
            items.append((page, source))
    return items


def report_outputs():
    """Each page, marked for Snakemake's report under its paper section with its caption."""
    return {
        page.page: report(
            path("report_page", page=page.page),
            caption=str(REPO / "workflow" / "report" / f"{page.page}.rst"),
            category=page.section,
            subcategory=page.subsection,
            labels={"result": page.title},
        )
        for page, _ in report_items()
    }


def report_runs(wildcards):
    """Each page's run note (arcbench.report.run_notes): this scale's counts, which its caption
    states before the paper's (Snakemake's report renders it from `params.runs`)."""
    return {page.page: run_note(page.page, config) for page, _ in report_items()}


def report_pages(wildcards):
    """Per page: its source file, kind, title and caption file (the script's params)."""
    return [
        {
            "page": page.page,
            "source": source,
            "kind": page.kind,
            "title": page.title,
            "caption": str(REPO / "workflow" / "report" / f"{page.page}.rst"),
            "output": path("report_page", page=page.page),
        }
        for page, source in report_items()
    ]
