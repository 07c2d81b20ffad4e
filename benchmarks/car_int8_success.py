"""Success rate of a tri-fold car actor in float32 and with dynamic int8 Linear layers, on the same episodes.

    python benchmarks/car_int8_success.py <tri-fold run dir> [--episodes 100]

Both actors drive the run's own evaluation env (CNN2 in the loop if the run had it) from the same seed, so the
difference is the quantisation's alone; prints both rates with 95 % Wilson intervals and the change.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import torch
from tensordict.nn import TensorDictModule

from nrnh_torchrl.core.checkpoint import load_checkpoint
from nrnh_torchrl.export.car import mlp_from_state_dict
from nrnh_torchrl.export.quantize import quantized_actor
from nrnh_torchrl.nrnh.trifold_env import car_env_config, make_car_env
from nrnh_torchrl.nrnh.trifold_eval import evaluate_car


class Batched(torch.nn.Module):
    """Quantised Linear layers want a batch dimension; a single-env rollout gives one observation."""

    def __init__(self, module: torch.nn.Module) -> None:
        super().__init__()
        self.module = module

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.module(obs.reshape(-1, obs.shape[-1])).reshape(*obs.shape[:-1], -1)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--episodes", type=int, default=100)
    args = ap.parse_args()
    torch.set_num_threads(1)
    summary = json.loads((args.run_dir / "summary.json").read_text())
    state = load_checkpoint(args.run_dir / summary["checkpoints"][-1])
    plain = state["config"]
    cnn2 = summary["perception"]["cnn2"]
    cnn2 = None if cnn2 is None else Path(cnn2)
    env_cfg = car_env_config(plain["env"], "continuous", cnn2)
    seed = int(plain["seed"]) + int(plain["eval"]["seed_offset"])
    env = make_car_env(env_cfg, plain.get("reward"), seed, cnn2)
    actor = mlp_from_state_dict(state["nets"]["actor"])
    rows = {}
    for name, module in (("float32", actor), ("int8", quantized_actor(actor))):
        policy = TensorDictModule(Batched(module), in_keys=["observation"], out_keys=["action"])
        rows[name] = evaluate_car(env, policy, args.episodes, seed)
    env.close()
    for name, r in rows.items():
        lo, hi = r["success_ci"]
        print(f"{name}: success {r['success_rate']:.3f} [{lo:.3f}, {hi:.3f}] (n={r['n']}), "
              f"mean return {r['mean_return']:.2f}")
    print(f"int8 - float32 success: {rows['int8']['success_rate'] - rows['float32']['success_rate']:+.3f}")


if __name__ == "__main__":
    main()
