# Stage: result tables (results/tables/*.csv).


rule undertraining_table:
    input:
        undertraining_inputs,
    output:
        "results/tables/undertraining.csv",
    log:
        "logs/undertraining_table/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("undertraining_table.py"),
        entries=undertraining_entries,
    script:
        "../scripts/undertraining_table.py"


rule official_audits:
    input:
        official_audits_inputs,
    output:
        csv="results/tables/official_audits.csv",
        tex="results/tables/official_audits.tex",
    log:
        "logs/official_audits/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("official_audits.py"),
        entries=official_audits_entries,
        settings=audit_settings,
    script:
        "../scripts/official_audits.py"
