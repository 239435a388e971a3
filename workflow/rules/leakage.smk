# Stage: the leakage audit. Per model x env (the tables that read those score tables depend on
# it), and over everything the workflow scores in results/audits/leakage.json.


rule leakage_audit:
    input:
        leakage_inputs,
    output:
        "results/audits/leakage/{model}/{env}.json",
    log:
        "logs/leakage_audit/{model}/{env}.log",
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
