"""The encoder-swap visual examples: per env, a representative misranked anchor, the latent
pick and the best candidate replayed in the simulator and rendered (arcbench.report.examples)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

from arcbench.formats import tables
from arcbench.infra.job import job
from arcbench.report import examples
from arcbench.report.figures import render

with job(snakemake) as j:
    s = snakemake.params.settings
    shown = [
        examples.build(
            entry["env"],
            s["env_settings"],
            *(
                tables.read(kind, entry[kind])
                for kind in ("anchors", "candidates", "scores", "costs")
            ),
            s["frames"],
            s["size"],
        )
        for entry in snakemake.params.entries
    ]
    for ex in shown:
        print(
            f"{ex.env}: anchor {ex.anchor_id}, pick {ex.picked} ({ex.picked_cost:.4f}), "
            f"best {ex.best} ({ex.best_cost:.4f})"
        )
    pdf, png = render(examples.draw(shown, s["label"]))
    j.write_bytes(snakemake.output.pdf, pdf)
    j.write_bytes(snakemake.output.png, png)
