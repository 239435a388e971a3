# Stage: the HTML report (`make report`, Snakemake's --report): one self-contained result page
# per table and figure - its rows or image, caption, the producing job's rule, code and params,
# and its lineage - marked for the report under the paper's sections.


include: "helpers/report.smk"


rule report_pages:
    input:
        [source for _, source in report_items()],
    output:
        **report_outputs(),
    log:
        "logs/report_pages/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("report_pages.py"),
        pages=report_pages,
        runs=report_runs,
    script:
        "../scripts/report_pages.py"


# results/summary.md: every paper table with ours beside the paper's, stamped with the scale,
# the resolved config's hash and each table's code fingerprint (no timings: a DAG artifact).
rule summary:
    input:
        unpack(comparison_tables),
        comparison=path("table_csv", table="paper_comparison"),
    output:
        path("summary"),
    log:
        "logs/summary/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("summary.py"),
        scale=SCALE,
        config_sha256=CONFIG_SHA256,
        tables=comparison_tables(),
    script:
        "../scripts/summary.py"
