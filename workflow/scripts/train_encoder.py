"""Pre-train one env's local encoder variant on its dataset's frames (arcbench.models.local)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import numpy as np
from tqdm import tqdm

from arcbench.infra.job import job
from arcbench.models.checkpoint import save_bytes
from arcbench.models.local import encoder_steps, state_parts, train_local_encoder
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    settings = snakemake.params.settings
    configure_torch(j.threads, settings["device"])
    images = np.load(snakemake.input.data)["images"]  # [trajectories, frames, H, W, 3]
    desc = f"encoder steps ({settings['objective']})"
    with tqdm(total=encoder_steps(settings), desc=desc, mininterval=5.0) as bar:
        encoder = train_local_encoder(images, settings, bar.update, j.resume())
    j.write_bytes(snakemake.output[0], save_bytes(state_parts(encoder)))
    n_params = sum(p.numel() for p in encoder.parameters())
    print(f"encoder: {n_params} parameters, {images.shape[0] * images.shape[1]} frames")
