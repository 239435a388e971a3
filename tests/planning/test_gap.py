"""The closed-loop gap's planners on the real Wall simulator with a tiny world model: the mixing
rule, the online agreement records, raw CEM repeating the masking study's episodes, and a
stopped planner's job resuming with the bytes of one that ran through."""

from __future__ import annotations

import io

import numpy as np
import pytest
import torch
from scipy.stats import spearmanr
from test_action_probe import LINEAR, _pool
from tiny import stop_after, tiny_model

from arcbench.envs.wall import WallEnv
from arcbench.infra.resume import Resume
from arcbench.planning import gap
from arcbench.planning.action_probe import ProbeCost, fit_probes, prefix_data
from arcbench.planning.cem import CEMConfig
from arcbench.planning.episodes import LatentCost, run_episode
from arcbench.planning.gap import GapCost, GapSpec, gap_tables, mix, run_gap, standardise
from arcbench.planning.study import episode_anchor

CEM = {"iterations": 2, "samples": 8, "elites": 3, "horizon": 6}


def _z(x: np.ndarray) -> np.ndarray:
    return (x - x.mean()) / x.std()


def test_the_mixing_rule_standardises_both_costs_per_candidate_set() -> None:
    raw = torch.tensor([3.0, 1.0, 2.0, 10.0])
    probe = torch.tensor([0.1, 0.4, 0.2, 0.3])
    assert mix(raw, probe, 0.0) is raw and mix(raw, probe, 1.0) is probe
    expected = 0.75 * _z(raw.numpy()) + 0.25 * _z(probe.numpy())
    np.testing.assert_allclose(mix(raw, probe, 0.25).numpy(), expected, rtol=1e-6)
    # the units of either cost do not matter: an affine rescale leaves the mixture unchanged
    torch.testing.assert_close(mix(100 * raw - 7, probe, 0.5), mix(raw, probe, 0.5))
    # a constant set orders nothing: the mixture is the other cost's order
    flat = torch.full((4,), 2.5)
    assert torch.equal(standardise(flat), torch.zeros(4))
    assert torch.equal(torch.argsort(mix(flat, probe, 0.5)), torch.argsort(probe))


@pytest.fixture(scope="module")
def probes() -> dict:
    anchors, candidates, costs, *_ = _pool(40)
    data = np.load(io.BytesIO(prefix_data(lambda s: WallEnv(), anchors, candidates, costs, "c")))
    return fit_probes(dict(data), LINEAR, seed=0, threads=1)


def test_gap_cost_records_spearman_and_argmin_agreement_on_every_set(probes: dict) -> None:
    model, env = tiny_model(), WallEnv()
    goal, state = np.array([20.0, 30.0]), np.array([13.0, 25.0])
    latent = LatentCost(model, env, goal, "official_l2")
    probe = ProbeCost(probes, env, model.normalisation, goal)
    cost = GapCost(latent, probe, 0.5)
    cost.observe(state)
    samples = 0.3 * torch.randn(4, 16, 10, generator=torch.Generator().manual_seed(1))
    mixed = cost(samples)
    raw, predicted = latent(samples), probe(samples)
    assert cost.spearman == [pytest.approx(spearmanr(raw, predicted).statistic)]
    assert cost.agree == [int(torch.argmin(raw) == torch.argmin(predicted))]
    torch.testing.assert_close(mixed, mix(raw, predicted, 0.5))


def _spec(planner: str, weight: float) -> GapSpec:
    return GapSpec(env="wall", planner=planner, weight=weight, seeds=(100,), episodes=1, k=1,
                   steps=30, objective="official_l2", cem=CEMConfig(**CEM))  # fmt: skip


def test_raw_cem_repeats_the_masking_episode_and_every_iteration_is_recorded(
    probes: dict,
) -> None:
    model, env = tiny_model(), WallEnv()
    done, costs = run_gap(model, env, _spec("raw", 0.0), probes, root_seed=0)
    [(seed, i, k, anchor, result)] = done
    assert (seed, i, k) == (100, 0, 1)
    assert anchor.start.tolist() == episode_anchor(env, 0, 100, 0, 30).start.tolist()
    masking = run_episode(model, env, anchor, 1, CEMConfig(**CEM), 30, "official_l2", 100, 0)
    assert result.states.tobytes() == masking.states.tobytes()
    assert len(costs[0].spearman) == len(costs[0].agree) == 6 * CEM["iterations"]
    [(*_, probed)], _ = run_gap(model, env, _spec("probe", 1.0), probes, root_seed=0)
    assert probed.states.tobytes() != masking.states.tobytes()  # the probe steers the episode


def test_a_stopped_planner_resumes_with_the_bytes_of_one_that_ran_through(
    probes: dict, tmp_path, monkeypatch
) -> None:
    """A mixed planner (its agreement records are part of the row) stopped after 3 of its 4
    episodes, then rerun with a fresh model and simulator: the kept 3 are read back, not
    planned, and the table and trajectories are byte-identical."""
    spec = GapSpec(env="wall", planner="mix", weight=0.5, seeds=(100, 101), episodes=2, k=2,
                   steps=10, objective="official_l2", cem=CEMConfig(**CEM))  # fmt: skip
    through = gap_tables(spec, "tiny", *run_gap(tiny_model(), WallEnv(), spec, probes, 0))
    resume = Resume(tmp_path / "job")
    with pytest.raises(KeyboardInterrupt):
        run_gap(tiny_model(), WallEnv(), spec, probes, 0, stop_after(3), resume)
    assert resume.kept() == 3
    ran = []
    planned = gap._gap_episode
    monkeypatch.setattr(gap, "_gap_episode", lambda *a: ran.append(a) or planned(*a))
    again = run_gap(tiny_model(), WallEnv(), spec, probes, 0, resume=resume)
    assert len(ran) == 4 - 3
    assert gap_tables(spec, "tiny", *again) == through
