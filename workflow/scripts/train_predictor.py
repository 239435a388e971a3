"""Train one env's AdaLN predictor on the frozen encoder's latents of its dataset; save it in
the released checkpoint layout plus `arch` and the dataset's normalisation `stats`."""

import json
from pathlib import Path

import numpy as np
from tqdm import tqdm

from arcbench.datasets import model_actions
from arcbench.models.checkpoint import load_file, save_bytes
from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig
from arcbench.models.predictor_adaln import AdaLNConfig
from arcbench.models.train import encode_frames, train_predictor
from arcbench.provenance import job
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    settings = snakemake.params.settings
    configure_torch(snakemake.threads, settings["device"])
    data = np.load(snakemake.input.data)
    stats = json.loads(Path(snakemake.input.stats).read_text())
    encoder = DinoVisionTransformer(ViTConfig(**settings["encoder_arch"]))
    encoder.load_state_dict(load_file(snakemake.input.encoder))
    latents = encode_frames(encoder, data["images"], device=settings["device"])
    fs = stats["frameskip"]
    n = len(data["actions"])
    actions = (model_actions(data["actions"], fs) - np.array(stats["action_mean"])) / np.array(
        stats["action_std"]
    )
    proprio = (data["proprio"] - np.array(stats["proprio_mean"])) / np.array(stats["proprio_std"])
    grid = settings["encoder_arch"]["img_size"] // settings["encoder_arch"]["patch_size"]
    config = AdaLNConfig(
        enc_dim=settings["encoder_arch"]["embed_dim"],
        action_dim=actions.shape[-1],
        proprio_dim=proprio.shape[-1],
        grid=(grid, grid),
        **settings["arch"],
    )
    windows = n * (latents.shape[1] - settings["hist"] - settings["rollout_steps"] + 1)
    with tqdm(
        total=settings["epochs"] * max(1, windows // settings["batch"]),
        desc="predictor steps",
        mininterval=5.0,
    ) as bar:
        predictor, proprio_encoder = train_predictor(
            latents,
            proprio.astype(np.float32),
            actions.astype(np.float32),
            config,
            settings["epochs"],
            settings["batch"],
            settings["lr"],
            settings["seed"],
            hist=settings["hist"],
            rollout_steps=settings["rollout_steps"],
            progress=bar.update,
            device=settings["device"],
        )
    checkpoint = {
        "predictor": {k: v.contiguous() for k, v in predictor.state_dict().items()},
        "proprio_encoder": {k: v.contiguous() for k, v in proprio_encoder.state_dict().items()},
        "opt": None,
        "scaler": None,
        "epoch": settings["epochs"],
        "arch": {
            "encoder": settings["encoder_arch"],
            "predictor": config.as_dict(),
            "image_size": settings["encoder_arch"]["img_size"],
        },
        "stats": stats,
    }
    j.write_bytes(snakemake.output[0], save_bytes(checkpoint))
