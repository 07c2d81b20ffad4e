"""Update throughput of our SAC/TD3/DDPG learners versus plain-PyTorch updates of the same maths.

Sizes: 31-dim observation (SphereNav stage 1), 2-dim action, 256x256 ReLU MLPs, batch 256, twin Q
(SAC/TD3). Every contestant samples a batch from a 100k-transition buffer and does one full update (critic,
actor, temperature, soft target update; TD3 with policy delay 2). Contestants: ours (the learner as
training uses it), "before" (the same learner without its speed-ups: torchrl's loss modules called as
they are, foreach Adam, torchrl's SoftUpdate), plain PyTorch, and with ``--sb3`` Stable-Baselines3
(``pip install -e .[bench]``; its ``train(gradient_steps=n)`` runs n updates in one call, which favours it).
Repeats are interleaved so machine noise hits all alike; ratios are ours / other from the same run (higher is
better). ``--device cuda`` runs every contestant's networks, optimisers and buffer on the GPU (ours as
``device=cuda`` builds them), timed with the GPU synchronised.

    python benchmarks/update_throughput.py [--algos sac td3 ddpg] [--threads 1 2] [--updates 300]
                                           [--repeats 3] [--sb3] [--device cpu|cuda]
"""

from __future__ import annotations

import argparse
import copy
import os
import statistics
import time

import torch
from omegaconf import OmegaConf
from torch import nn
from torchrl.objectives import SoftUpdate

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.core.device import resolve_device
from nrnh_torchrl.core.envs import make_env
from nrnh_torchrl.core.learner import Learner

OBS, ACT, BATCH, HIDDEN, BUFFER = 31, 2, 256, 256, 100_000


def mlp(i: int, o: int) -> nn.Sequential:
    return nn.Sequential(nn.Linear(i, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, o))


class Buffer:
    def __init__(self, device: torch.device) -> None:
        self.device = device
        self.obs = torch.randn(BUFFER, OBS, device=device)
        self.act = torch.rand(BUFFER, ACT, device=device) * 2 - 1
        self.rew = torch.randn(BUFFER, 1, device=device)
        self.nobs = torch.randn(BUFFER, OBS, device=device)
        self.done = torch.rand(BUFFER, 1, device=device) < 0.01

    def sample(self) -> tuple[torch.Tensor, ...]:
        idx = torch.randint(BUFFER, (BATCH,), device=self.device)
        return self.obs[idx], self.act[idx], self.rew[idx], self.nobs[idx], self.done[idx].float()


def soft_update(target: nn.Module, source: nn.Module, tau: float) -> None:
    with torch.no_grad():
        torch._foreach_lerp_(list(target.parameters()), list(source.parameters()), tau)


class PlainSAC:
    """Textbook SAC update in plain PyTorch (tanh-Gaussian actor, twin Q, auto temperature)."""

    def __init__(self) -> None:
        self.actor = mlp(OBS, 2 * ACT)
        self.q = nn.ModuleList([mlp(OBS + ACT, 1), mlp(OBS + ACT, 1)])
        self.q_t = copy.deepcopy(self.q)
        self.log_alpha = torch.zeros((), requires_grad=True)
        self.opt_a = torch.optim.Adam(self.actor.parameters(), 3e-4, foreach=True)
        self.opt_q = torch.optim.Adam(self.q.parameters(), 3e-4, foreach=True)
        self.opt_alpha = torch.optim.Adam([self.log_alpha], 3e-4, foreach=True)
        self.target_entropy = -float(ACT)

    def _sample(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        loc, pre_scale = self.actor(obs).chunk(2, -1)
        scale = nn.functional.softplus(pre_scale) + 1e-4
        u = loc + scale * torch.randn_like(loc)
        a = torch.tanh(u)
        logp = (torch.distributions.Normal(loc, scale).log_prob(u) - torch.log1p(-a.pow(2) + 1e-6)).sum(-1, True)
        return a, logp

    def _qmin(self, nets: nn.ModuleList, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        x = torch.cat([obs, act], -1)
        return torch.min(nets[0](x), nets[1](x))

    def update(self, buf: Buffer) -> None:
        obs, act, rew, nobs, done = buf.sample()
        alpha = self.log_alpha.exp().detach()
        with torch.no_grad():
            na, nlogp = self._sample(nobs)
            y = rew + 0.99 * (1 - done) * (self._qmin(self.q_t, nobs, na) - alpha * nlogp)
        x = torch.cat([obs, act], -1)
        loss_q = sum(nn.functional.mse_loss(q(x), y) for q in self.q)
        a, logp = self._sample(obs)
        loss_a = (alpha * logp - self._qmin(self.q, obs, a)).mean()
        loss_alpha = -(self.log_alpha * (logp.detach() + self.target_entropy)).mean()
        self.opt_q.zero_grad()
        self.opt_a.zero_grad()
        self.opt_alpha.zero_grad()
        loss_q.backward(inputs=list(self.q.parameters()))
        loss_a.backward(inputs=list(self.actor.parameters()))
        loss_alpha.backward()
        self.opt_q.step()
        self.opt_a.step()
        self.opt_alpha.step()
        soft_update(self.q_t, self.q, 0.005)


class PlainTD3:
    """Textbook TD3 update in plain PyTorch (target smoothing, twin Q, policy delay 2)."""

    def __init__(self) -> None:
        self.actor = nn.Sequential(mlp(OBS, ACT), nn.Tanh())
        self.actor_t = copy.deepcopy(self.actor)
        self.q = nn.ModuleList([mlp(OBS + ACT, 1), mlp(OBS + ACT, 1)])
        self.q_t = copy.deepcopy(self.q)
        self.opt_a = torch.optim.Adam(self.actor.parameters(), 3e-4, foreach=True)
        self.opt_q = torch.optim.Adam(self.q.parameters(), 3e-4, foreach=True)
        self.n = 0

    def update(self, buf: Buffer) -> None:
        self.n += 1
        obs, act, rew, nobs, done = buf.sample()
        with torch.no_grad():
            noise = (torch.randn_like(act) * 0.2).clamp(-0.5, 0.5)
            na = (self.actor_t(nobs) + noise).clamp(-1, 1)
            xn = torch.cat([nobs, na], -1)
            y = rew + 0.99 * (1 - done) * torch.min(self.q_t[0](xn), self.q_t[1](xn))
        x = torch.cat([obs, act], -1)
        loss_q = sum(nn.functional.mse_loss(q(x), y) for q in self.q)
        self.opt_q.zero_grad()
        loss_q.backward()
        self.opt_q.step()
        if self.n % 2 == 0:
            loss_a = -self.q[0](torch.cat([obs, self.actor(obs)], -1)).mean()
            self.opt_a.zero_grad()
            loss_a.backward(inputs=list(self.actor.parameters()))
            self.opt_a.step()
            soft_update(self.q_t, self.q, 0.005)
            soft_update(self.actor_t, self.actor, 0.005)


class PlainDDPG:
    """Textbook DDPG update in plain PyTorch (one critic, target actor and critic)."""

    def __init__(self) -> None:
        self.actor = nn.Sequential(mlp(OBS, ACT), nn.Tanh())
        self.actor_t = copy.deepcopy(self.actor)
        self.q = mlp(OBS + ACT, 1)
        self.q_t = copy.deepcopy(self.q)
        self.opt_a = torch.optim.Adam(self.actor.parameters(), 3e-4, foreach=True)
        self.opt_q = torch.optim.Adam(self.q.parameters(), 3e-4, foreach=True)

    def update(self, buf: Buffer) -> None:
        obs, act, rew, nobs, done = buf.sample()
        with torch.no_grad():
            y = rew + 0.99 * (1 - done) * self.q_t(torch.cat([nobs, self.actor_t(nobs)], -1))
        loss_q = nn.functional.mse_loss(self.q(torch.cat([obs, act], -1)), y)
        loss_a = -self.q(torch.cat([obs, self.actor(obs)], -1)).mean()
        self.opt_q.zero_grad()
        self.opt_a.zero_grad()
        loss_q.backward(inputs=list(self.q.parameters()))
        loss_a.backward(inputs=list(self.actor.parameters()))
        self.opt_q.step()
        self.opt_a.step()
        soft_update(self.q_t, self.q, 0.005)
        soft_update(self.actor_t, self.actor, 0.005)


class SB3:
    """Stable-Baselines3's own update (``model.train``) on a replay buffer filled with the same kind of data."""

    def __init__(self, algo: str, device: torch.device) -> None:
        import gymnasium as gym
        import numpy as np
        import stable_baselines3 as sb3
        from stable_baselines3.common.logger import configure

        class Dummy(gym.Env):
            observation_space = gym.spaces.Box(-np.inf, np.inf, (OBS,), np.float32)
            action_space = gym.spaces.Box(-1.0, 1.0, (ACT,), np.float32)

        cls = {"sac": sb3.SAC, "td3": sb3.TD3, "ddpg": sb3.DDPG}[algo]
        kwargs = {"policy_kwargs": {"net_arch": [HIDDEN, HIDDEN]}, "buffer_size": BUFFER, "batch_size": BATCH,
                  "learning_starts": 0, "device": str(device)}
        self.model = cls("MlpPolicy", Dummy(), **kwargs)
        self.model.set_logger(configure(None, []))
        rb, g = self.model.replay_buffer, np.random.default_rng(0)
        rb.observations[:] = g.standard_normal(rb.observations.shape, dtype=np.float32)
        rb.next_observations[:] = g.standard_normal(rb.next_observations.shape, dtype=np.float32)
        rb.actions[:] = g.uniform(-1, 1, rb.actions.shape).astype(np.float32)
        rb.rewards[:] = g.standard_normal(rb.rewards.shape, dtype=np.float32)
        rb.dones[:] = g.random(rb.dones.shape) < 0.01
        rb.full, rb.pos = True, 0

    def run(self, n: int) -> None:
        self.model.train(gradient_steps=n, batch_size=BATCH)


class Ours:
    """Our registry-built learner sampling from a torchrl TensorDictReplayBuffer."""

    def __init__(self, algo: str, device: torch.device, before: bool = False) -> None:
        from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
        from torchrl.data.replay_buffers import RandomSampler

        from nrnh_torchrl.core.offpolicy import uniform_sampler

        env_cfg = OmegaConf.to_container(OmegaConf.load("conf/env/spherenav_stage1.yaml"))
        algo_cfg = OmegaConf.to_container(OmegaConf.load(f"conf/algo/{algo}.yaml"))
        algo_cfg["batch_size"] = BATCH
        algo_cfg["fast_losses"] = not before
        env = make_env(env_cfg, None, 0, None)
        assert env.observation_spec["observation"].shape[-1] == OBS
        parts = build_algorithm(algo_cfg, env, device)
        if before:  # the learner without its speed-ups: torchrl's losses, foreach Adam, torchrl's SoftUpdate
            for g in parts.groups.values():
                group = g.optimizer.param_groups[0]
                g.optimizer = torch.optim.Adam(group["params"], lr=group["lr"], foreach=True)
            parts.target_updater = SoftUpdate(parts.loss, tau=float(algo_cfg["tau"]))
        self.learner = Learner(parts)
        td = env.fake_tensordict().expand(BUFFER).clone()
        td["observation"] = torch.randn(BUFFER, OBS)
        td["next", "observation"] = torch.randn(BUFFER, OBS)
        td["action"] = torch.rand(BUFFER, ACT) * 2 - 1
        td["next", "reward"] = torch.randn(BUFFER, 1)
        td["next", "done"] = torch.rand(BUFFER, 1) < 0.01
        td["next", "terminated"] = td["next", "done"].clone()
        self.rb = TensorDictReplayBuffer(storage=LazyTensorStorage(BUFFER, device=device), sampler=RandomSampler(),
                                         batch_size=BATCH)
        self.rb.extend(td.select("observation", "action", ("next", "observation"), ("next", "reward"),
                                 ("next", "done"), ("next", "terminated")))
        env.close()
        self.sample = self.rb.sample if before else uniform_sampler(self.rb)

    def update(self, _buf: Buffer) -> None:
        # sampling and report=False as in the training loop (which converts only the losses it logs)
        self.learner.update(self.sample(), report=False)


def synchronize(device: torch.device) -> None:
    if device.type == "cuda":
        torch.cuda.synchronize(device)


def rate(model: object, buf: Buffer, n: int) -> float:
    """Updates per second over ``n`` updates, after 10 warm-up updates (the GPU drained before each clock read)."""
    if isinstance(model, SB3):
        model.run(10)
        synchronize(buf.device)
        t = time.perf_counter()
        model.run(n)
        synchronize(buf.device)
        return n / (time.perf_counter() - t)
    for _ in range(10):
        model.update(buf)
    synchronize(buf.device)
    t = time.perf_counter()
    for _ in range(n):
        model.update(buf)
    synchronize(buf.device)
    return n / (time.perf_counter() - t)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--updates", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--algos", nargs="+", default=["sac", "td3", "ddpg"])
    ap.add_argument("--sb3", action="store_true", help="also time Stable-Baselines3 (pip install -e .[bench])")
    ap.add_argument("--device", default="cpu", help="cpu, cuda or cuda:<index>: where every contestant learns")
    args = ap.parse_args()
    device = resolve_device(args.device)
    torch.manual_seed(0)
    buf = Buffer(device)
    plain = {"sac": PlainSAC, "td3": PlainTD3, "ddpg": PlainDDPG}
    gpu = f"; {torch.cuda.get_device_name(device)}" if device.type == "cuda" else ""
    print(f"load average (1, 5, 15 min) at start: {os.getloadavg()}; {os.cpu_count()} CPUs; device {device}{gpu}")
    sb3_cols = "| SB3 upd/s | ours/SB3 " if args.sb3 else ""
    print(f"| algo | threads | ours upd/s | before upd/s | plain upd/s {sb3_cols}| ours/plain "
          f"| before/plain |")
    print("|---|---|---|---|---|" + ("---|---|" if args.sb3 else "") + "---|---|")
    for algo in args.algos:
        for threads in args.threads:
            torch.set_num_threads(threads)
            models = {"ours": Ours(algo, device), "before": Ours(algo, device, before=True)}
            with torch.device(device):  # the plain contestants' modules and tensors are created there
                models["plain"] = plain[algo]()
            if args.sb3:
                models["sb3"] = SB3(algo, device)
            torch.set_num_threads(threads)  # in case a library changed it while building
            rates: dict[str, list[float]] = {k: [] for k in models}
            for _ in range(args.repeats):  # interleaved: drifting load hits every contestant alike
                for name, model in models.items():
                    rates[name].append(rate(model, buf, args.updates))
            med = {k: statistics.median(v) for k, v in rates.items()}
            sb3_vals = f"| {med['sb3']:.1f} | {med['ours'] / med['sb3']:.2f} " if args.sb3 else ""
            print(f"| {algo} | {threads} | {med['ours']:.1f} | {med['before']:.1f} | {med['plain']:.1f} {sb3_vals}"
                  f"| {med['ours'] / med['plain']:.2f} | {med['before'] / med['plain']:.2f} |", flush=True)
    print(f"load average (1, 5, 15 min) at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
