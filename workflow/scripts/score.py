"""Score one pool with one world model under each configured latent objective: one long-format
score table per objective."""

from tqdm import tqdm

from arcbench.envs.registry import make_env
from arcbench.formats import tables
from arcbench.infra.job import job
from arcbench.infra.store import sha256_file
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
    source = {
        "name": snakemake.wildcards.model,
        "source": settings["source"],
        "predictor_sha256": sha256_file(snakemake.input.predictor),
        "encoder_sha256": sha256_file(snakemake.input.encoder),
    }
    chosen = [scorers.get(name) for name in snakemake.params.scorers]
    with tqdm(total=candidates.num_rows, desc="candidates scored", mininterval=5.0) as bar:
        scores = scorers.score_with_model(
            model, env, anchors, candidates, chosen, settings["batch"], bar.update
        )
    env.close()
    for scorer, path in zip(chosen, snakemake.output, strict=True):
        j.write_bytes(path, scorers.score_table(candidates, scores[scorer.name], scorer, source))
