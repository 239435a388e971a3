"""Each undertraining budget's predictor of one env: its training loss on every development
trajectory (arcbench.models.heldout), the evidence its schedule was chosen on."""

from arcbench.infra.jobserver import delegate

delegate(snakemake)  # first: a job server runs the job, if one is up (arcbench.infra.jobserver)

import numpy as np
from tqdm import tqdm

from arcbench.formats import tables
from arcbench.infra.job import job
from arcbench.models.heldout import heldout_losses
from arcbench.models.train import encode_frames
from arcbench.models.world_model import load_world_model
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    settings = snakemake.params.settings
    configure_torch(j.threads, settings["device"])
    data = dict(np.load(snakemake.input.data))
    budgets = list(zip(snakemake.params.epochs, snakemake.input.predictors, strict=True))
    epochs, losses, latents = [], [], None
    with tqdm(total=len(budgets) * len(data["images"]), desc="held-out trajectories") as bar:
        for budget, predictor in budgets:
            model = load_world_model(snakemake.input.encoder, predictor, {}, settings["device"])
            if latents is None:  # every budget has the same encoder: its frames once
                latents = encode_frames(model.encoder, data["images"], device=settings["device"])
            per = heldout_losses(
                model, latents, data, settings["hist"], settings["rollout_steps"], bar.update
            )
            epochs.append(np.full(len(per), budget))
            losses.append(per)
    columns = {
        "predictor_epochs": np.concatenate(epochs),
        "trajectory": np.tile(np.arange(len(data["images"])), len(budgets)),
        "loss": np.concatenate(losses),
    }
    j.write_bytes(snakemake.output[0], tables.to_bytes("heldout_losses", columns))
