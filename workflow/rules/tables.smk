# Stage: result tables (results/tables/*.csv).


include: "helpers/tables.smk"


rule undertraining_table:
    input:
        undertraining_inputs,
    output:
        path("table_csv", table="undertraining"),
    log:
        "logs/undertraining_table/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("undertraining_table.py"),
        entries=undertraining_entries,
        settings=audit_settings,
    script:
        "../scripts/undertraining_table.py"


rule official_audits:
    input:
        audited(official_audits_entries),
    output:
        **table_files("official_audits"),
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


# Table 2's columns under the official evaluation's true cost beside ours (a sensitivity).
rule cost_definition_sensitivity:
    input:
        cost_sensitivity_inputs,
    output:
        **table_files("cost_definition_sensitivity"),
    log:
        "logs/cost_definition_sensitivity/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("cost_definition_sensitivity.py"),
        entries=cost_sensitivity_entries,
        settings=audit_settings,
    script:
        "../scripts/cost_definition_sensitivity.py"


# Our offline datasets' action and proprio statistics beside the released DATA_STATS.
rule data_stats_comparison:
    input:
        unpack(stats_comparison_inputs),
    output:
        **table_files("data_stats_comparison"),
    log:
        "logs/data_stats_comparison/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("data_stats_comparison.py"),
        official={
            "envs": {
                env: {"data_stats": config["official"]["envs"][env]["data_stats"]}
                for env in OFFICIAL_COST_ENVS
            }
        },
    script:
        "../scripts/data_stats_comparison.py"


# Users' world models (plug-ins) audited exactly as Table 2: same script, same columns.
use rule official_audits as plugin_audits with:
    input:
        audited(plugin_audits_entries),
    output:
        **table_files("plugin_audits"),
    log:
        "logs/plugin_audits/all.log",
    params:
        code=fingerprint("official_audits.py"),
        entries=plugin_audits_entries,
        settings=audit_settings,


rule maze_mirage:
    input:
        audited(maze_mirage_entries),
    output:
        **table_files("maze_mirage"),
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
        audited(encoder_swap_entries),
    output:
        **table_files("vjepa_encoder_swap"),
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
        audited(encoder_swap_entries),
    output:
        **table_files("family_decomposition"),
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
        path("table_csv", table="paper_comparison"),
    log:
        "logs/paper_comparison/all.log",
    conda:
        "../envs/arcbench.yaml"
    params:
        code=fingerprint("paper_comparison.py"),
        tables=comparison_tables(),
        objective=config["closed_loop"]["objective"][0],
    script:
        "../scripts/paper_comparison.py"


rule repair_table:
    input:
        repair_inputs,
    output:
        **table_files("repair"),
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
        **table_files("topology_stress"),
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
        path("table_csv", table="cem_budget"),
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
