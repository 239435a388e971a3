"""Pre-train one env's local encoder (masked latents vs an EMA target) on its dataset's frames."""

import numpy as np
from tqdm import tqdm

from arcbench.models.checkpoint import save_bytes
from arcbench.models.dinov2 import ViTConfig
from arcbench.models.train import pretrain_encoder, pretrain_video_encoder, random_encoder
from arcbench.provenance import job
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    settings = snakemake.params.settings
    configure_torch(snakemake.threads, settings["device"])
    images = np.load(snakemake.input.data)["images"]  # [trajectories, frames, H, W, 3]
    frames = images.reshape(-1, *images.shape[-3:])
    config = ViTConfig(**settings["arch"])
    steps, batch, lr, seed, device = (
        settings[k] for k in ("steps", "batch", "lr", "seed", "device")
    )
    objective = settings["objective"]
    with tqdm(
        total=steps if objective != "none" else 0,
        desc=f"encoder steps ({objective})",
        mininterval=5.0,
    ) as bar:
        if objective == "image":
            encoder = pretrain_encoder(frames, config, steps, batch, lr, seed, bar.update, device)
        elif objective == "video":
            encoder = pretrain_video_encoder(
                images, config, steps, batch, lr, seed, bar.update, device
            )
        else:
            encoder = random_encoder(config, seed)
    j.write_bytes(
        snakemake.output[0],
        save_bytes({k: v.contiguous() for k, v in encoder.state_dict().items()}),
    )
    print(
        f"encoder: {sum(p.numel() for p in encoder.parameters())} parameters, {len(frames)} frames"
    )
