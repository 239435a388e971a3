"""Where each table and figure sits in the HTML report: the paper's sections, in order.

One entry per result page (`results/report/pages/{page}.html`): a table (`results/tables/`), a
figure (`results/figures/*.png`) or the text of `results/summary.md`, its report category (the paper's section) and
subcategory, and its caption file (`workflow/report/{page}.rst`, the paper's caption where the
paper has the item). Pure Python: the workflow reads it while building the DAG.
"""

from __future__ import annotations

from dataclasses import dataclass

FIXED = "4. Fixed-candidate results"
PROBE = FIXED  # the probe is section 4.3
PLANNING = "5. From ranking to planning"
CONTROLS = "Controls, plug-ins and the paper comparison"


@dataclass(frozen=True)
class Page:
    name: str  # the table's or figure's name
    kind: str  # table | figure | text (results/summary.md)
    section: str  # report category
    subsection: str  # report subcategory

    @property
    def title(self) -> str:
        """The result's label in the report and its page's title (one label: Snakemake's report
        turns a second, few-valued label into a toggle that hides results)."""
        return f"{self.name} ({self.kind})"

    @property
    def page(self) -> str:
        """The page's (and its caption file's) name: figures are prefixed."""
        return f"figure_{self.name}" if self.kind == "figure" else self.name


PAGES = (
    Page("official_audits", "table", FIXED, "4.1 Official objectives misrank candidates"),
    Page("official_audits", "figure", FIXED, "4.1 Official objectives misrank candidates"),
    Page("maze_mirage", "table", FIXED, "4.1 Official objectives misrank candidates"),
    Page("vjepa_encoder_swap", "table", FIXED, "4.2 Video-pretrained encoders"),
    Page("family_decomposition", "table", FIXED, "4.2 Video-pretrained encoders"),
    Page("vjepa_mirage_examples", "figure", FIXED, "4.2 Video-pretrained encoders"),
    Page("repair", "table", PROBE, "4.3 Localizability probe"),
    Page("topology_stress", "table", FIXED, "4.4 Topology stress"),
    Page("topology_stress", "figure", FIXED, "4.4 Topology stress"),
    Page("cem_budget", "table", PLANNING, "5.1 Sampling budget"),
    Page("cem_budget", "figure", PLANNING, "5.1 Sampling budget"),
    Page("closed_loop_gap", "table", PLANNING, "5.2 Fixed-candidate-to-closed-loop gap"),
    Page("masking", "table", PLANNING, "5.3 Closed-loop replanning masks the failure"),
    Page("replan_k", "table", PLANNING, "5.3 Closed-loop replanning masks the failure"),
    Page("replan_k", "figure", PLANNING, "5.3 Closed-loop replanning masks the failure"),
    Page("mirage_enrichment", "table", PLANNING, "5.3 Closed-loop replanning masks the failure"),
    Page("planning_diagnosis", "table", PLANNING, "5.3 Closed-loop replanning masks the failure"),
    Page("channel_attribution", "table", PLANNING, "5.3 Closed-loop replanning masks the failure"),
    Page("masking_example", "figure", PLANNING, "5.3 Closed-loop replanning masks the failure"),
    Page("vjepa_masking", "table", PLANNING, "5.3 Encoder-swap cadence"),
    Page("vjepa_replan_k", "figure", PLANNING, "5.3 Encoder-swap cadence"),
    Page("undertraining", "table", CONTROLS, "Undertraining"),
    Page("cost_definition_sensitivity", "table", CONTROLS, "Cost definition"),
    Page("data_stats_comparison", "table", CONTROLS, "Dataset statistics"),
    Page("plugin_audits", "table", CONTROLS, "Plug-ins"),
    Page("paper_comparison", "table", CONTROLS, "Paper comparison"),
    Page("summary", "text", CONTROLS, "Paper comparison"),
)
