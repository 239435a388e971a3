"""Table 4: per probe domain, the hard baseline, the probe, the raw latent scorer and the
negative control on the locked test split; the probe's improvement over the hard baseline and
the circularity controls."""

from arcbench import metrics, tables
from arcbench.audits import model_label
from arcbench.provenance import job
from arcbench.repair import circularity, improvement, method_summary
from arcbench.report import to_csv, to_tex

METHODS = {
    "hard_baseline": "hard",
    "probe": "probe",
    "latent": "raw latent rollout (official L2)",
    "context_alignment": "negative control (context alignment)",
}
COLUMNS = [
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
]

with job(snakemake) as j:
    s = snakemake.params.settings
    rows = []
    for entry in snakemake.params.entries:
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
                row |= improvement(
                    per["hard_baseline"], per[method], s["level"], s["resamples"], s["seed"]
                )
            if method == "probe":
                row |= controls
            rows.append(row)
    j.write_bytes(snakemake.output.csv, to_csv(rows))
    for row in rows:
        ci = (row.get("improvement_ci_low"), row.get("improvement_ci_high"))
        row["ci"] = "---" if ci[0] is None else f"[{ci[0]:.3f}, {ci[1]:.3f}]"
        for key in ("permutation_p", "wilcoxon_p"):
            row[key] = "---" if key not in row else f"{row[key]:.2g}"
    caption = (
        "Localizability probe (diagnostic, not a method) on the locked test split, "
        "validation-only selection; models trained locally in this DAG."
    )
    j.write_bytes(snakemake.output.tex, to_tex(rows, COLUMNS, caption))
