"""The frozen world model's latent differences |goal - predicted final latent| of every candidate
of one pool: the features of the latent-ridge hard baseline (deployable: no costs read)."""

from arcbench.infra.job import job, trace_before_imports

trace_before_imports(snakemake)  # first: the imports below would otherwise run twice

from tqdm import tqdm

from arcbench.envs.registry import make_env
from arcbench.formats import arrays, tables
from arcbench.models import scorers
from arcbench.models.world_model import load_world_model
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    settings = snakemake.params.settings
    configure_torch(j.threads, settings["device"])
    anchors = tables.read("anchors", snakemake.input.anchors)
    candidates = tables.read("candidates", snakemake.input.candidates)
    model = load_world_model(
        snakemake.input.encoder, snakemake.input.predictor, settings["official"], settings["device"]
    )
    env = make_env(snakemake.wildcards.env, snakemake.params.env_settings)
    with tqdm(total=candidates.num_rows, desc="candidates unrolled", mininterval=5.0) as bar:
        latent = scorers.latent_differences(
            model, env, anchors, candidates, settings["batch"], bar.update
        )
    env.close()
    j.write_bytes(snakemake.output[0], arrays.npz_bytes({"latent": latent}))
