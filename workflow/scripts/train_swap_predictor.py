"""Train one env's encoder-swap predictor (DINO-WM, at the encoder's width) on a released frozen
backbone's latents of its dataset, re-rendered at the official image size; save it in the
released DINO-WM layout plus `arch` and the dataset's `stats` (arcbench.models.swap_training)."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import json
from pathlib import Path

import numpy as np
from tqdm import tqdm

from arcbench.envs.registry import make_env
from arcbench.infra.job import job
from arcbench.models.checkpoint import save_bytes
from arcbench.models.local import predictor_steps
from arcbench.models.swap_training import train_swap_predictor
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    settings = snakemake.params.settings
    configure_torch(j.threads, settings["device"])
    data = dict(np.load(snakemake.input.data))
    stats = json.loads(Path(snakemake.input.stats).read_text())
    env = make_env(snakemake.wildcards.env, snakemake.params.env_settings)
    frames = data["images"].shape[0] * data["images"].shape[1]
    with (
        tqdm(total=frames, desc="frames encoded", mininterval=5.0) as encoded,
        tqdm(
            total=predictor_steps(data, settings), desc="predictor steps", mininterval=5.0
        ) as steps,
    ):
        checkpoint = train_swap_predictor(
            data,
            stats,
            snakemake.input.encoder,
            env,
            settings,
            (encoded.update, steps.update),
            j.resume(),
        )
    env.close()
    j.write_bytes(snakemake.output[0], save_bytes(checkpoint))
