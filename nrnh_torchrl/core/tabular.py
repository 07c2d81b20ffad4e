"""Tabular Q-learning and SARSA (paper eqs. 3–4, Table 1: γ 0.75, α 0.3) and their runner, ``algo.kind: tabular``.

The methods need a Discrete observation (UR3: ``env.params.obs=cell``, which the algo configs select). The Q-table
is sparse (rows of visited states only): the UR3 lattice has ~178k cells of which an agent visits a few thousand,
so checkpoints stay small. Training is by episodes (``algo.episodes``, Table 1's M), with an ε schedule per episode.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path

import gymnasium as gym
import numpy as np

from nrnh_torchrl.core.checkpoint import CheckpointManager, restore_or_raise
from nrnh_torchrl.core.envs import make_gym_env
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.run_logger import MetricLogger, exp_name, make_logger
from nrnh_torchrl.evaluation.metrics import Episode, outcome_of, summarize

log = logging.getLogger(__name__)
METHODS = ("q_learning", "sarsa")
SCHEDULES = ("linear", "exponential", "constant")


def td_target(method: str, next_row: np.ndarray, next_action: int, reward: float, terminated: bool,
              gamma: float) -> float:
    """r + γ·max_a Q(s', a) (Q-learning, eq. 3) or r + γ·Q(s', a') with a' the next action taken (SARSA, eq. 4)."""
    if terminated:
        return float(reward)
    bootstrap = float(np.max(next_row)) if method == "q_learning" else float(next_row[next_action])
    return float(reward) + gamma * bootstrap


class EpsilonSchedule:
    """ε per episode: linear from ``start`` to ``end`` over ``decay_episodes``, exponential (× ``rate`` per
    episode, floored at ``end``) or constant ``start``."""

    def __init__(self, cfg: Mapping) -> None:
        self.schedule = cfg.get("schedule", "linear")
        if self.schedule not in SCHEDULES:
            raise ConfigError(f"algo.epsilon.schedule={self.schedule!r} is not known; allowed: {', '.join(SCHEDULES)}")
        self.start, self.end = float(cfg["start"]), float(cfg.get("end", cfg["start"]))
        if not 0.0 <= self.end <= self.start <= 1.0:
            raise ConfigError(f"algo.epsilon start={self.start}, end={self.end} are invalid; "
                              "expected 0 <= end <= start <= 1")
        self.decay_episodes = max(1, int(cfg.get("decay_episodes", 1)))
        self.rate = float(cfg.get("rate", 0.99))

    def __call__(self, episode: int) -> float:
        if self.schedule == "constant":
            return self.start
        if self.schedule == "exponential":
            return max(self.end, self.start * self.rate**episode)
        return max(self.end, self.start - (self.start - self.end) * episode / self.decay_episodes)


class TabularAgent:
    """A sparse Q-table with ε-greedy action choice (ties broken at random) and the TD(0) update."""

    def __init__(self, method: str, n_actions: int, alpha: float, gamma: float, q_init: float = 0.0) -> None:
        if method not in METHODS:
            raise ConfigError(f"algo.method={method!r} is not known; allowed: {', '.join(METHODS)}")
        if not 0.0 < alpha <= 1.0:
            raise ConfigError(f"algo.alpha={alpha!r} is invalid; expected a number in (0, 1]")
        self.method, self.n_actions, self.alpha, self.gamma = method, int(n_actions), float(alpha), float(gamma)
        self.q_init = float(q_init)
        self.q: dict[int, np.ndarray] = {}
        self.updates = 0

    def row(self, state: int) -> np.ndarray:
        found = self.q.get(int(state))
        return found if found is not None else np.full(self.n_actions, self.q_init)

    def greedy(self, state: int, rng: np.random.Generator | None = None) -> int:
        row = self.row(state)
        if rng is None:
            return int(np.argmax(row))
        return int(rng.choice(np.flatnonzero(row == row.max())))

    def act(self, state: int, eps: float, rng: np.random.Generator) -> int:
        return int(rng.integers(self.n_actions)) if rng.random() < eps else self.greedy(state, rng)

    def update(self, s: int, a: int, r: float, s2: int, a2: int, terminated: bool) -> float:
        """One TD(0) step on Q(s, a); returns the TD error."""
        target = td_target(self.method, self.row(s2), a2, r, terminated, self.gamma)
        row = self.q.setdefault(int(s), self.row(s).copy())
        err = target - row[a]
        row[a] += self.alpha * err
        self.updates += 1
        return float(err)

    def state_dict(self) -> dict:
        states = np.array(sorted(self.q), dtype=np.int64)
        rows = np.stack([self.q[s] for s in states]) if len(states) else np.zeros((0, self.n_actions))
        return {"states": states, "rows": rows, "updates": self.updates}

    def load_state_dict(self, state: Mapping) -> None:
        rows = np.asarray(state["rows"], dtype=float)
        if rows.ndim != 2 or (len(rows) and rows.shape[1] != self.n_actions):
            raise ValueError(f"Q-table has shape {rows.shape}, expected (states, {self.n_actions})")
        self.q = {int(s): rows[i].copy() for i, s in enumerate(state["states"])}
        self.updates = int(state["updates"])


def _check_spaces(env: gym.Env, env_name: str) -> None:
    bad = [name for name, space in (("observation", env.observation_space), ("action", env.action_space))
           if not isinstance(space, gym.spaces.Discrete)]
    if bad:
        raise ConfigError(f"tabular methods need Discrete observation and action spaces; env={env_name!r} has a "
                          f"non-discrete {' and '.join(bad)} space (for ur3_reach use env.params.obs=cell)")


def run_episode(env: gym.Env, agent: TabularAgent, eps: float, rng: np.random.Generator, learn: bool,
                seed: int | None = None) -> Episode:
    """One episode, learning on every step if ``learn``; ε = 0 with ``rng=None`` ties gives the greedy policy."""
    s, _ = env.reset(seed=seed)
    a = agent.act(s, eps, rng) if learn else agent.greedy(s)
    ret, length, info = 0.0, 0, {}
    while True:
        s2, r, terminated, truncated, info = env.step(a)
        a2 = agent.act(s2, eps, rng) if learn else agent.greedy(s2)
        if learn:
            agent.update(s, a, r, s2, a2, terminated)
        ret, length, s, a = ret + float(r), length + 1, s2, a2
        if terminated or truncated:
            break
    return Episode(ret=ret, length=length,
                   outcome=outcome_of(bool(info.get("success", False)), bool(info.get("collision", False))))


class TabularRun:
    """Trains for ``algo.episodes`` episodes, evaluating greedily and checkpointing by frames like the DRL loop."""

    def __init__(self, plain: Mapping, run_dir: Path, logger: MetricLogger) -> None:
        algo, env_cfg, reward_cfg = plain["algo"], plain["env"], plain.get("reward")
        self.plain, self.algo, self.seed, self.logger = plain, algo, int(plain["seed"]), logger
        self.env = make_gym_env(env_cfg, reward_cfg)
        self.eval_env = make_gym_env(env_cfg, reward_cfg)
        _check_spaces(self.env, env_cfg["name"])
        self.agent = TabularAgent(algo["method"], self.env.action_space.n, algo["alpha"], algo["gamma"],
                                  algo.get("q_init", 0.0))
        self.epsilon = EpsilonSchedule(algo["epsilon"])
        self.rng = np.random.default_rng(self.seed)
        self.ckpts = CheckpointManager(run_dir, keep=plain["train"]["keep_checkpoints"])
        self.frames, self.episodes = 0, 0
        self.eval_history: list[dict] = []
        self.checkpoints_written: list[str] = []

    def close(self) -> None:
        self.env.close()
        self.eval_env.close()

    def state_dict(self) -> dict:
        return {"q_table": self.agent.state_dict(), "rng": self.rng.bit_generator.state, "config": dict(self.plain),
                "progress": {"frames": self.frames, "episodes": self.episodes, "eval_history": self.eval_history},
                "checkpoints_written": list(self.checkpoints_written)}

    def load_state_dict(self, state: Mapping) -> None:
        self.agent.load_state_dict(state["q_table"])
        self.rng.bit_generator.state = state["rng"]
        progress = state["progress"]
        self.frames, self.episodes = int(progress["frames"]), int(progress["episodes"])
        self.eval_history = list(progress["eval_history"])
        self.checkpoints_written = list(state["checkpoints_written"])

    def save(self) -> None:
        name = self.ckpts.path_for(self.frames).name
        if name not in self.checkpoints_written:
            self.checkpoints_written.append(name)
        self.ckpts.save(self.state_dict(), self.frames)

    def evaluate(self, episodes: int) -> dict:
        base = self.seed + int(self.plain["eval"]["seed_offset"])
        eps = [run_episode(self.eval_env, self.agent, 0.0, self.rng, learn=False, seed=base if i == 0 else None)
               for i in range(episodes)]
        result = summarize(eps)
        self.eval_history.append({"frames": self.frames, **result})
        self.logger.log({"eval/success_rate": result["success_rate"], "eval/mean_return": result["mean_return"],
                         "eval/mean_length": result["mean_length"]}, step=self.frames)
        return result

    def run(self) -> dict:
        tr, ev = self.plain["train"], self.plain["eval"]
        every_eval, every_ckpt = int(ev["every_frames"]), int(tr["checkpoint_every_frames"])
        next_eval = (self.frames // every_eval + 1) * every_eval
        next_ckpt = (self.frames // every_ckpt + 1) * every_ckpt
        total, first = int(self.algo["episodes"]), True
        while self.episodes < total:
            eps = self.epsilon(self.episodes)
            # the first reset of this process is seeded (also after a resume: the env's episode log needs it)
            ep = run_episode(self.env, self.agent, eps, self.rng, learn=True, seed=self.seed if first else None)
            first = False
            self.episodes += 1
            self.frames += ep.length
            self.logger.log({"train/episode_return": ep.ret, "train/episode_length": ep.length, "train/epsilon": eps,
                             "train/success": float(ep.outcome == "success")}, step=self.frames)
            if self.frames >= next_eval and self.episodes < total:
                next_eval = (self.frames // every_eval + 1) * every_eval
                self.evaluate(int(ev["episodes"]))
            if self.frames >= next_ckpt and self.episodes < total:
                next_ckpt = (self.frames // every_ckpt + 1) * every_ckpt
                self.save()
        final = self.evaluate(int(ev["final_episodes"]))
        self.save()
        return final


def run_tabular(plain: dict, run_dir: Path, resume: dict | None) -> dict:
    """Tabular Q-learning / SARSA on a gymnasium env with Discrete spaces (no TorchRL wrapper needed)."""
    for key in ("method", "alpha", "gamma", "episodes", "epsilon"):
        if key not in plain["algo"]:
            raise ConfigError(f"algo={plain['algo'].get('name')!r} (kind tabular) is missing algo.{key}")
    if isinstance(plain["algo"]["episodes"], bool) or not isinstance(plain["algo"]["episodes"], int) \
            or plain["algo"]["episodes"] < 1:
        raise ConfigError(f"algo.episodes={plain['algo']['episodes']!r} is invalid; expected an integer >= 1")
    resume_step = None if resume is None else int(resume["state"]["progress"]["frames"])
    logger = make_logger(plain["logger"], run_dir, exp_name(plain), resume_step)
    job = None
    try:
        job = TabularRun(plain, run_dir, logger)
        restore_or_raise(job.load_state_dict, resume)
        final = job.run()
        log.info("tabular %s: %d episodes, %d frames, %d Q rows", plain["algo"]["name"], job.episodes, job.frames,
                 len(job.agent.q))
        return {"frames": job.frames, "episodes": job.episodes, "updates": job.agent.updates, "eval": final,
                "eval_history": job.eval_history, "checkpoints": list(job.checkpoints_written),
                "q_table_rows": len(job.agent.q), "epsilon_final": job.epsilon(job.episodes)}
    finally:
        logger.close()
        if job is not None:
            job.close()


def evaluate_saved(state: Mapping, episodes: int, seed: int) -> dict:
    """Greedy episodes of a saved Q-table (a tabular checkpoint's state) on the env it was trained on.

    The first reset is seeded with ``seed``; later resets draw on from it, as the run's own evaluation does.
    """
    plain = state["config"]
    env = make_gym_env(plain["env"], plain.get("reward"))
    try:
        _check_spaces(env, plain["env"]["name"])
        algo = plain["algo"]
        agent = TabularAgent(algo["method"], env.action_space.n, algo["alpha"], algo["gamma"], algo.get("q_init", 0.0))
        agent.load_state_dict(state["q_table"])
        eps = [run_episode(env, agent, 0.0, None, learn=False, seed=seed if i == 0 else None) for i in range(episodes)]
    finally:
        env.close()
    return {**summarize(eps), "outcomes": [e.outcome for e in eps]}
