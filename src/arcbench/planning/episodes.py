"""Closed-loop episodes: the CEM planner on a frozen world model, replanning every k chunks in
the real simulator, as the official `plan_evaluator.unroll_agent`.

Each plan encodes the current observation (rendered from the simulator's state), plans in
normalised model actions with the planning objective on the model's unroll (`final_latents` and
the same objectives that score the fixed pools: one code path), keeps the first min(k, L)
chunks, denormalises them, splits each into `frameskip` env actions, clips them to the env's
action box and executes them open-loop. The horizon is L = min(H, chunks left). Success is the
official criterion at the final state (`Env.success`).

Before each plan the cost observes the current state and the episode's past (`EpisodePast`: the
start state and executed env actions of every chunk so far), so a model with history (a `lewm`
with `history` > 1) conditions on what was really executed; a history-free model ignores it, and
its episodes are what they were before the past was handed over.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import torch

from arcbench.envs.base import Anchor, Env
from arcbench.formats import tables
from arcbench.models.normalisation import Normalisation
from arcbench.models.objectives import OBJECTIVES
from arcbench.models.world_model import WorldModel
from arcbench.planning.cem import CEMConfig, PlanningError, plan


@dataclass(frozen=True)
class Episode:
    """One executed episode: every env state [steps + 1, S], the executed env actions
    [steps, a], and what the table reports."""

    states: np.ndarray
    actions: np.ndarray
    plan_steps: tuple[int, ...]  # env steps executed after each plan
    success: bool
    final_cost: float
    plans: int
    planner_queries: int

    def as_arrays(self) -> dict[str, np.ndarray]:
        """Every field as an array, for a stopped job's kept units (infra.resume); exact:
        float64 and integer arrays round-trip bit for bit."""
        return {
            "states": self.states,
            "actions": self.actions,
            "plan_steps": np.asarray(self.plan_steps, dtype=np.int64),
            "success": np.asarray(self.success),
            "final_cost": np.asarray(self.final_cost, dtype=np.float64),
            "plans": np.asarray(self.plans, dtype=np.int64),
            "planner_queries": np.asarray(self.planner_queries, dtype=np.int64),
        }

    @classmethod
    def from_arrays(cls, kept: dict[str, np.ndarray]) -> Episode:
        return cls(
            states=kept["states"],
            actions=kept["actions"],
            plan_steps=tuple(int(n) for n in kept["plan_steps"]),
            success=bool(kept["success"]),
            final_cost=float(kept["final_cost"]),
            plans=int(kept["plans"]),
            planner_queries=int(kept["planner_queries"]),
        )


@dataclass(frozen=True)
class EpisodePast:
    """What an episode executed before the current plan, oldest first: the state at the start
    of each chunk [C, S] and the env actions executed in it [C, frameskip, a]; C = 0 at the
    first plan."""

    states: np.ndarray
    chunks: np.ndarray

    @classmethod
    def of(cls, states: list[np.ndarray], actions: list[np.ndarray], frameskip: int) -> EpisodePast:
        """The past of the loop's executed `states` (one per env step, the start first) and
        `actions` (one array per plan, [steps, a])."""
        done = len(states) - 1
        if not actions:
            return cls(np.stack(states)[:0], np.zeros((0, frameskip, 0)))
        executed = np.concatenate(actions)
        return cls(
            np.stack(states[0:done:frameskip]),
            executed.reshape(done // frameskip, frameskip, executed.shape[-1]),
        )

    def last(self, n: int) -> EpisodePast:
        """The most recent `n` chunks (all of them where fewer were executed)."""
        lo = max(0, len(self.states) - n)
        return EpisodePast(self.states[lo:], self.chunks[lo:])


def noise_seed(seed: int, episode: int, plan_index: int) -> int:
    """The seed of one plan's torch.Generator: its own stream per (seed, episode, plan), so a
    rerun of any episode is identical and no two plans share noise."""
    words = f"cem/{seed}/{episode}/{plan_index}".encode()
    return int.from_bytes(hashlib.sha256(words).digest()[:8], "little")


def executed_actions(norm: Normalisation, env: Env, actions: torch.Tensor) -> np.ndarray:
    """Samples [L, N, A] in normalised model actions -> what the env would execute, [N, L *
    frameskip, a]: denormalised, split into env steps and clipped to the env's action box."""
    executed = np.stack([norm.env_actions(a) for a in actions.transpose(0, 1).numpy()])
    if env.action_box is not None:
        executed = np.clip(executed, *env.action_box)
    return executed


class LatentCost:
    """The planning objective of samples [L, N, A] from one context towards one goal. A model
    with `history` > 1 also gets the context's past: the episode's last history - 1 chunks,
    encoded once per plan (`past_context`); before any chunk ran, every slot is padding."""

    def __init__(self, model: WorldModel, env: Env, goal: np.ndarray, objective: str) -> None:
        self.model, self.env, self.objective = model, env, OBJECTIVES[objective]
        self.history = int(getattr(model, "history", 1))
        self.goal_v, self.goal_p = self._latents(goal)
        self.ctx_v, self.ctx_p = self.goal_v, self.goal_p
        self.past: dict[str, object] = {}

    def _latents(self, state: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
        image = self.env.render(state[None], self.model.image_size)
        return self.model.encode(image), self.model.proprio_features(self.env.proprio(state[None]))

    def observe(self, state: np.ndarray, past: EpisodePast | None = None) -> None:
        """Re-encode the current observation (every plan starts from a fresh one) and, for a
        model with history, the past it conditions on."""
        self.ctx_v, self.ctx_p = self._latents(state)
        if self.history > 1:
            recent = (past or EpisodePast.of([state], [], self.env.frameskip)).last(
                self.history - 1
            )
            images = self.env.render(recent.states, self.model.image_size)
            proprio = self.env.proprio(recent.states)
            self.past = {"past": self.model.past_context(images, proprio, recent.chunks)}

    @torch.inference_mode()
    def __call__(self, actions: torch.Tensor) -> torch.Tensor:
        n = actions.shape[1]
        vis, prop = self.model.final_latents(
            self.ctx_v.expand(n, -1, -1), self.ctx_p.expand(n, -1, -1), actions, **self.past
        )
        return self.objective(vis, prop, self.goal_v, self.goal_p, self.model.alpha).float()


class SimulatorCost:
    """The oracle: each sample executed in the real simulator from the current state, its true
    cost to the goal - what a planner with a perfect world model and the true cost would see.
    Only the planning diagnosis uses it (it separates model quality from planner budget and the
    success threshold); it is never a deployable scorer."""

    def __init__(self, model: WorldModel, env: Env, goal: np.ndarray) -> None:
        self.env, self.norm, self.goal = env, model.normalisation, np.asarray(goal)
        self.state = self.goal

    def observe(self, state: np.ndarray, past: EpisodePast | None = None) -> None:
        self.state = np.asarray(state)

    def __call__(self, actions: torch.Tensor) -> torch.Tensor:
        executed = executed_actions(self.norm, self.env, actions)
        n = len(executed)
        final = self.env.rollout(np.repeat(self.state[None], n, 0), executed)[:, -1]
        cost = self.env.true_cost(final, np.repeat(self.goal[None], n, 0))
        return torch.from_numpy(cost).float()


def planning_cost(
    model: WorldModel, env: Env, goal: np.ndarray, objective: str
) -> LatentCost | SimulatorCost:
    """The cost a plan is scored by: the model's latent objective, or the diagnosis' oracle."""
    if objective == tables.ORACLE_OBJECTIVE:
        return SimulatorCost(model, env, goal)
    return LatentCost(model, env, goal, objective)


class PlanCost(Protocol):
    """What the planner scores samples with: re-pointed at the current state and the episode's
    past before each plan, then called with every sample of an iteration ([L, N, A] normalised
    model actions -> [N])."""

    def observe(self, state: np.ndarray, past: EpisodePast | None = None) -> None: ...

    def __call__(self, actions: torch.Tensor) -> torch.Tensor: ...


def run_episode(
    model: WorldModel,
    env: Env,
    anchor: Anchor,
    k: int,
    config: CEMConfig,
    steps: int,
    objective: str,
    seed: int,
    episode: int,
) -> Episode:
    """Plan and execute one episode of `steps` env steps, replanning every `k` chunks, with the
    planning objective `objective` (a latent objective, or the diagnosis' oracle)."""
    cost = planning_cost(model, env, anchor.goal, objective)
    return execute_episode(model, env, anchor, k, config, steps, cost, seed, episode)


def execute_episode(
    model: WorldModel,
    env: Env,
    anchor: Anchor,
    k: int,
    config: CEMConfig,
    steps: int,
    cost: PlanCost,
    seed: int,
    episode: int,
) -> Episode:
    """One episode under any `PlanCost` (the closed-loop gap's probe and mixtures plug in here;
    the loop, its noise streams and the execution are the same for every cost)."""
    where = f"{env.name} episode {episode} (seed {seed}, k={k})"
    if not 1 <= k <= config.horizon:
        raise PlanningError(f"{where}: k must be in 1..horizon {config.horizon}")
    if steps % env.frameskip:
        raise PlanningError(f"{where}: {steps} env steps is not a multiple of {env.frameskip}")
    norm, action_dim = model.normalisation, env.action_dim * env.frameskip
    states, actions = [np.asarray(anchor.start, dtype=np.float64)], []
    done = plans = 0
    while done < steps:
        length = min(config.horizon, (steps - done) // env.frameskip)
        cost.observe(states[-1], EpisodePast.of(states, actions, env.frameskip))
        generator = torch.Generator().manual_seed(noise_seed(seed, episode, plans))
        chunks = plan(cost, length, action_dim, config, generator, k, f"{where} plan {plans}")
        executed = executed_actions(norm, env, chunks[:, None])[0]
        states += list(env.rollout(states[-1][None], executed[None])[0, 1:])
        actions.append(executed)
        done += len(executed)
        plans += 1
    final = states[-1][None]
    goal = np.asarray(anchor.goal, dtype=np.float64)[None]
    return Episode(
        states=np.stack(states),
        actions=np.concatenate(actions),
        plan_steps=tuple(len(a) for a in actions),
        success=bool(env.success(final, goal)[0]),
        final_cost=float(env.true_cost(final, goal)[0]),
        plans=plans,
        planner_queries=plans * config.iterations * config.samples,
    )


def replay(
    env: Env, start: np.ndarray, actions: np.ndarray, plan_steps: tuple[int, ...]
) -> np.ndarray:
    """Re-execute a stored episode from its start state, plan by plan as it ran (each plan's
    actions from the state the previous one ended in): the states [T + 1, S], which must equal
    the stored ones exactly (the simulators restore their full state)."""
    states = [np.asarray(start, dtype=np.float64)]
    lo = 0
    for n in plan_steps:
        states += list(env.rollout(states[-1][None], actions[None, lo : lo + n])[0, 1:])
        lo += n
    return np.stack(states)
