# ARC-Bench workflow. Thin on purpose: configuration, includes and the `all` target; rules live
# in workflow/rules/, logic in src/arcbench/.


configfile: workflow.source_path("config.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/jobserver.smk"
include: "workflow/rules/targets.smk"
include: "workflow/rules/checkpoints.smk"
include: "workflow/rules/datasets.smk"
include: "workflow/rules/models.smk"
include: "workflow/rules/candidates.smk"
include: "workflow/rules/scores.smk"
include: "workflow/rules/probe.smk"
include: "workflow/rules/leakage.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/closed_loop.smk"
include: "workflow/rules/cadence.smk"
include: "workflow/rules/gap.smk"
include: "workflow/rules/lewm.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        all_targets(),
