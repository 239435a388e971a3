"""Train one env's AdaLN predictor on the frozen encoder's latents of its dataset; save it in
the released checkpoint layout plus `arch` and the dataset's normalisation `stats`."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import json
from pathlib import Path

import numpy as np
from tqdm import tqdm

from arcbench.infra.job import job
from arcbench.models.checkpoint import load_file, save_bytes
from arcbench.models.local import predictor_steps, train_local_predictor
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    settings = snakemake.params.settings
    configure_torch(j.threads, settings["device"])
    data = dict(np.load(snakemake.input.data))
    stats = json.loads(Path(snakemake.input.stats).read_text())
    total = predictor_steps(data, settings)
    with tqdm(total=total, desc="predictor steps", mininterval=5.0) as bar:
        checkpoint = train_local_predictor(
            data, stats, load_file(snakemake.input.encoder), settings, bar.update, j.resume()
        )
    j.write_bytes(snakemake.output[0], save_bytes(checkpoint))
