"""Pre-train one env's local encoder (masked latents vs an EMA target) on its dataset's frames."""

import numpy as np
from tqdm import tqdm

from arcbench.models.checkpoint import save_bytes
from arcbench.models.dinov2 import ViTConfig
from arcbench.models.train import pretrain_encoder
from arcbench.provenance import job
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    configure_torch(snakemake.threads)
    settings = snakemake.params.settings
    images = np.load(snakemake.input.data)["images"]
    frames = images.reshape(-1, *images.shape[-3:])
    config = ViTConfig(**settings["arch"])
    with tqdm(total=settings["steps"], desc="encoder steps", mininterval=5.0) as bar:
        encoder = pretrain_encoder(
            frames,
            config,
            settings["steps"],
            settings["batch"],
            settings["lr"],
            settings["seed"],
            bar.update,
            settings["device"],
        )
    j.write_bytes(
        snakemake.output[0],
        save_bytes({k: v.contiguous() for k, v in encoder.state_dict().items()}),
    )
    print(
        f"encoder: {sum(p.numel() for p in encoder.parameters())} parameters, {len(frames)} frames"
    )
