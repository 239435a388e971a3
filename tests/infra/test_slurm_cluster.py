"""The SLURM test cluster leaves the machine as it found it: every daemon runs from the private
config and munge key of its state folder, and nothing under /etc/slurm or /etc/munge is created
or changed while it is up."""

from __future__ import annotations

import os
import subprocess

from conftest import SlurmCluster, tree_state


def test_the_cluster_runs_from_its_private_config_and_key(slurm_cluster: SlurmCluster) -> None:
    conf = str(slurm_cluster.conf)
    daemons = slurm_cluster.daemons()
    for daemon in ("slurmctld", "slurmd"):
        line = daemons[daemon]
        assert line[line.index("-f") + 1] == conf, line
    munge_dir = (slurm_cluster.state / "munge.dir").read_text().strip()
    assert f"--key-file={munge_dir}/munge.key" in daemons["munged"]
    assert f"--socket={munge_dir}/munge.socket" in daemons["munged"]
    assert f"AuthInfo=socket={munge_dir}/munge.socket" in slurm_cluster.conf.read_text()
    assert os.environ["SLURM_CONF"] == conf  # the session's clients read it too
    ping = subprocess.run(["scontrol", "ping"], capture_output=True, text=True, timeout=30)
    assert "UP" in ping.stdout, ping.stdout + ping.stderr
    # a job step whose environment lost SLURM_CONF (as Snakemake's drops it) still reaches it
    step = subprocess.run(
        ["sbatch", "--wait", "--parsable", "--wrap", "env -u SLURM_CONF srun true",
         "--output", str(slurm_cluster.state / "step.log")],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert step.returncode == 0, step.stderr + (slurm_cluster.state / "step.log").read_text()
    assert tree_state() == slurm_cluster.system_config_before  # /etc/slurm, /etc/munge untouched
