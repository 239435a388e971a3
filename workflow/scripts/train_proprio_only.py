"""Train one env's proprio-only control (arcbench.models.proprio_only) on lewm's dataset with
lewm's settings; save its predictor file and the training report (held-out proprio errors)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import json
from pathlib import Path

import numpy as np
from tqdm import tqdm

from arcbench.infra.job import job
from arcbench.models.checkpoint import save_bytes
from arcbench.models.lewm_training import LeWMSettings
from arcbench.models.proprio_only import train_proprio_only
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    settings = LeWMSettings.from_dict(snakemake.params.settings)
    configure_torch(j.threads, settings.device)
    with np.load(snakemake.input.data) as archive:  # never its frames
        data = {name: archive[name] for name in ("actions", "proprio")}
    stats = json.loads(Path(snakemake.input.stats).read_text())
    with tqdm(total=settings.steps, desc="proprio-only steps", mininterval=5.0) as bar:
        parts, report = train_proprio_only(
            data, stats, settings, snakemake.params.image_size, bar.update, j.resume()
        )
    j.write_bytes(snakemake.output.predictor, save_bytes(parts))
    j.write_json(snakemake.output.report, report)
    print(f"held-out proprio errors: {report}")
