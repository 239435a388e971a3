# Stage: the leakage audit. Per model x env (the tables that read those score tables depend on
# it), and over everything the workflow scores in results/audits/leakage.json.


include: "helpers/leakage.smk"


rule leakage_audit:
    input:
        leakage_inputs,
    output:
        P.leakage,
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
        P.leakage_all,
    log:
        "logs/leakage_audit/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("leakage_audit.py"),
    script:
        "../scripts/leakage_audit.py"
