# Stage: the leakage audit. Per scope (one scored model) for the tables built on it, and over
# everything the workflow scores in results/audits/leakage.json.


rule leakage_audit:
    input:
        leakage_inputs,
    output:
        "results/audits/leakage/{scope}.json",
    log:
        "logs/leakage_audit/{scope}.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("leakage_audit.py"),
    script:
        "../scripts/leakage_audit.py"


rule leakage_audit_all:
    input:
        leakage_inputs,
    output:
        "results/audits/leakage.json",
    log:
        "logs/leakage_audit/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("leakage_audit.py"),
    script:
        "../scripts/leakage_audit.py"
