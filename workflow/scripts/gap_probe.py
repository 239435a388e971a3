"""The closed-loop gap's probe data: every train candidate of the env executed prefix by prefix
(its displacement after each chunk), checked against the train costs
(arcbench.planning.action_probe)."""

from arcbench.infra.job import job, trace_before_imports

trace_before_imports(snakemake)  # first: the imports below would otherwise run twice

from tqdm import tqdm

from arcbench.envs.registry import env_factory
from arcbench.formats import tables
from arcbench.planning.action_probe import prefix_data

with job(snakemake) as j:
    inputs = snakemake.input
    anchors = tables.read("anchors", inputs.anchors)
    candidates = tables.read("candidates", inputs.candidates)
    costs = tables.read("costs", inputs.costs)
    env = snakemake.wildcards.env
    factory = env_factory(env, snakemake.params.env_settings)
    with tqdm(total=candidates.num_rows, desc=f"{env} train prefixes", mininterval=2.0) as bar:
        data = prefix_data(factory, anchors, candidates, costs, inputs.costs, bar.update)
    j.write_bytes(snakemake.output[0], data)
