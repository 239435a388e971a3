"""Train one env's end-to-end JEPA (arcbench.models.lewm_training) on its own dataset; save
the encoder and predictor files and the training report (held-out prediction errors)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import json
from pathlib import Path

import numpy as np
from tqdm import tqdm

from arcbench.infra.job import job
from arcbench.models.checkpoint import save_bytes
from arcbench.models.lewm_training import LeWMSettings, train_lewm
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    settings = LeWMSettings.from_dict(snakemake.params.settings)
    configure_torch(j.threads, settings.device)
    data = dict(np.load(snakemake.input.data))
    stats = json.loads(Path(snakemake.input.stats).read_text())
    with tqdm(total=settings.steps, desc="lewm steps", mininterval=5.0) as bar:
        encoder, predictor, report = train_lewm(data, stats, settings, bar.update, j.resume())
    j.write_bytes(snakemake.output.encoder, save_bytes(encoder))
    j.write_bytes(snakemake.output.predictor, save_bytes(predictor))
    j.write_json(snakemake.output.report, report)
    print(f"held-out prediction errors: {report}")
