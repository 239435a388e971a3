"""The masking filmstrip: one episode at k=1 above k=6, replayed and rendered
(arcbench.report.masking_example)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import numpy as np

from arcbench.envs.registry import make_env
from arcbench.formats import tables
from arcbench.infra.job import job
from arcbench.report.figures import render
from arcbench.report.masking_example import build, draw

with job(snakemake) as j:
    s = snakemake.params.settings
    episodes = tables.read("episodes", snakemake.input.episodes).to_pandas()
    trajectories = dict(np.load(snakemake.input.trajectories))
    env = make_env(s["env"], s["env_settings"])
    try:
        strip = build(env, episodes, trajectories, s["frames"], s["size"])
    finally:
        env.close()
    print(f"{strip.env}: seed {strip.seed} episode {strip.episode}, rescued {strip.rescued}")
    pdf, png = render(draw(strip, s["model"]))
    j.write_bytes(snakemake.output.pdf, pdf)
    j.write_bytes(snakemake.output.png, png)
