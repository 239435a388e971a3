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
