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


rule maze_mirage:
    input:
        maze_mirage_inputs,
    output:
        csv="results/tables/maze_mirage.csv",
        tex="results/tables/maze_mirage.tex",
    log:
        "logs/maze_mirage/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("maze_mirage.py"),
        entries=maze_mirage_entries,
        settings=audit_settings,
    script:
        "../scripts/maze_mirage.py"


rule vjepa_encoder_swap:
    input:
        encoder_swap_inputs,
    output:
        csv="results/tables/vjepa_encoder_swap.csv",
        tex="results/tables/vjepa_encoder_swap.tex",
    log:
        "logs/vjepa_encoder_swap/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("vjepa_encoder_swap.py"),
        entries=encoder_swap_entries,
        settings=audit_settings,
    script:
        "../scripts/vjepa_encoder_swap.py"


rule family_decomposition:
    input:
        encoder_swap_inputs,
    output:
        csv="results/tables/family_decomposition.csv",
        tex="results/tables/family_decomposition.tex",
    log:
        "logs/family_decomposition/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("family_decomposition.py"),
        entries=encoder_swap_entries,
    script:
        "../scripts/family_decomposition.py"


rule paper_comparison:
    input:
        unpack(comparison_tables),
        paper=PAPER_NUMBERS,
    output:
        "results/tables/paper_comparison.csv",
    log:
        "logs/paper_comparison/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("paper_comparison.py"),
        tables=comparison_tables(),
    script:
        "../scripts/paper_comparison.py"


rule repair_table:
    input:
        repair_inputs,
    output:
        csv="results/tables/repair.csv",
        tex="results/tables/repair.tex",
    log:
        "logs/repair_table/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("repair_table.py"),
        entries=repair_entries,
        settings=audit_settings,
    script:
        "../scripts/repair_table.py"


rule topology_stress:
    input:
        topology_inputs,
    output:
        csv="results/tables/topology_stress.csv",
        tex="results/tables/topology_stress.tex",
    log:
        "logs/topology_stress/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("topology_stress.py"),
        entries=topology_entries,
        settings=audit_settings,
    script:
        "../scripts/topology_stress.py"


rule cem_budget:
    input:
        budget_inputs,
    output:
        "results/tables/cem_budget.csv",
    log:
        "logs/cem_budget/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("cem_budget.py"),
        entries=budget_entries,
        settings=budget_settings,
    script:
        "../scripts/cem_budget.py"
