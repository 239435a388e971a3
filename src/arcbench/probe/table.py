"""Table 4's rows: per probe domain, the hard baseline, the probe, the raw latent scorer and
the negative control on the locked test split, with the probe's paired improvement over the
hard baseline and the circularity controls (the evidence itself is `arcbench.probe.repair`).
"""

from __future__ import annotations

from typing import Any

from arcbench.audit import metrics
from arcbench.audit.summaries import model_label
from arcbench.formats import tables
from arcbench.probe.repair import circularity, improvement, method_summary
from arcbench.report.writers import TexSpec

# Table 4's methods, by the entry key of their score table, with their labels
METHODS = {
    "hard_baseline": "hard",
    "probe": "probe",
    "latent": "raw latent rollout (official L2)",
    "context_alignment": "negative control (context alignment)",
}


def repair_rows(entries: list[dict[str, Any]], settings: dict[str, Any]) -> list[dict[str, Any]]:
    """Table 4: per probe domain, each method's rank metrics on the locked test split; for the
    methods beside the hard baseline, the paired improvement over it; for the probe, the
    circularity controls."""
    level, resamples, seed = settings["level"], settings["resamples"], settings["seed"]
    rows = []
    for entry in entries:
        costs = tables.read("costs", entry["costs"])
        per, labels = {}, {}
        for method in METHODS:
            scores = tables.read("scores", entry[method])
            per[method] = metrics.per_anchor(metrics.joined(scores, costs))
            labels[method] = model_label(scores)
        controls = circularity(tables.read("terminals", entry["terminals"]), costs)
        for method, label in METHODS.items():
            row = {"env": entry["env"], "method": method, "method_label": label}
            row |= {"model": labels[method], **method_summary(per[method])}
            if method != "hard_baseline":
                row |= improvement(per["hard_baseline"], per[method], level, resamples, seed)
            if method == "probe":
                row |= controls
            rows.append(row)
    return rows


def _cells(row: dict[str, Any]) -> dict[str, str]:
    """The TeX's improvement CI and p-values; `---` where a row has none (the hard baseline)."""
    low, high = row.get("improvement_ci_low"), row.get("improvement_ci_high")
    cells = {"ci": "---" if low is None else f"[{low:.3f}, {high:.3f}]"}
    for key in ("permutation_p", "wilcoxon_p"):
        cells[key] = "---" if key not in row else f"{row[key]:.2g}"
    return cells


REPAIR = TexSpec(
    [
        ("env", "Domain"),
        ("method_label", "Method"),
        ("mean_top1_regret", "Top-1 regret"),
        ("hit@1", "Hit@1"),
        ("hit@3", "Hit@3"),
        ("mrr", "MRR"),
        ("pairwise_acc", "Pairwise acc."),
        ("spearman", "Spearman"),
        ("ndcg", "NDCG"),
        ("ci", "Improvement CI vs hard"),
        ("permutation_p", "Perm. $p$"),
        ("wilcoxon_p", "Wilcoxon $p$"),
    ],
    "Localizability probe (diagnostic, not a method) on the locked test split, "
    "validation-only selection; models trained locally in this DAG.",
    _cells,
)
