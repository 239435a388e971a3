"""Score one pool with one world model or plug-in: a long-format score table per objective."""

from arcbench.infra.job import job, trace_before_imports

trace_before_imports(snakemake)  # first: the imports below would otherwise run twice

from tqdm import tqdm

from arcbench.envs.registry import make_env
from arcbench.formats import tables
from arcbench.infra.store import sha256_file
from arcbench.models import scorers
from arcbench.models.plugin_specs import PluginSpec
from arcbench.models.plugins import score_with_plugin
from arcbench.models.world_model import load_world_model
from arcbench.runtime import configure_torch

with job(snakemake) as j:
    settings, inp = snakemake.params.settings, snakemake.input
    configure_torch(j.threads, settings["device"])
    anchors, candidates = (tables.read(k, inp[k]) for k in ("anchors", "candidates"))
    env = make_env(snakemake.wildcards.env, snakemake.params.env_settings)
    names, batch = snakemake.params.scorers, settings["batch"]
    bar = tqdm(total=candidates.num_rows, desc="candidates scored", mininterval=5.0)
    if "plugin" in settings:  # a user's model: imported, built and checked in this job
        spec = PluginSpec(**settings["plugin"])
        plug = {k: inp[k] for k in spec.inputs}
        scores = score_with_plugin(spec, plug, env, anchors, candidates, names, batch, bar.update)
        source = {"predictor_sha256": settings["plugin_sha256"], "encoder_sha256": ""}
    else:
        model = load_world_model(
            inp.encoder, inp.predictor, settings["official"], settings["device"]
        )
        chosen = [scorers.get(name) for name in names]
        scores = scorers.score_with_model(
            model, env, anchors, candidates, chosen, batch, bar.update
        )
        source = {f"{k}_sha256": sha256_file(inp[k]) for k in ("predictor", "encoder")}
    bar.close(), env.close()
    source = {"name": snakemake.wildcards.model, "source": settings["source"], **source}
    for name, path in zip(names, snakemake.output, strict=True):
        j.write_bytes(
            path, scorers.score_table(candidates, scores[name], scorers.get(name), source)
        )
