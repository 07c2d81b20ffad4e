"""Compute-efficiency study on the car task: success versus network width and training.

For each hidden width w (actor and critics [w, w]), NRNH-AR's full tri-fold run (SSL → USL → DRL) over seeds,
through ``+experiment=nrnh_table6`` restricted to NRNH-AR (each run an ordinary ``python train.py``), then:
the deterministic evaluation success pooled over seeds (Wilson 95 %), the training-episode success over the
DRL episodes (a 10-episode window, its curve per width), FLOPs per decision (actor MLP; CNN2, which runs only
when the car is blocked, stated apart), parameters, and DRL updates/s of eq. 12's loss at that width (batch
32, one thread, medians of alternating repeats in this process). Writes ``efficiency.md``/``.json`` and
``efficiency.png`` under ``--out``.

    python benchmarks/compute_efficiency.py --models-dir <perception run>/perception [--widths 32 64 128 256]
        [--seeds 1 2 3] [--episodes 60] [--out results/efficiency]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import torch
from tensordict import TensorDict
from torchrl.data import Bounded

from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.models.cnn import load_model
from nrnh_torchrl.models.flops import count_flops
from nrnh_torchrl.nrnh.handover import build_twin_nets
from nrnh_torchrl.nrnh.losses import NRNHDRLLoss

ROOT = Path(__file__).resolve().parents[1]
OBS_DIM = 10  # ultrasonic + C_c one-hot (5) + last action (4): conf/env/car_static_a.yaml
WINDOW = 10


def run_width(width: int, seeds: list[int], episodes: int, models_dir: str, out: Path) -> float:
    """NRNH-AR over ``seeds`` at hidden width ``width``; returns the wall time (s)."""
    args = ["+experiment=nrnh_table6", f"nrnh_table6.output_dir={out}", f"nrnh_table6.models_dir={models_dir}",
            f"nrnh_table6.seeds=[{','.join(map(str, seeds))}]", f"nrnh_table6.drl_episodes={episodes}",
            "nrnh_table6.run_methods=[NRNH-AR]", "nrnh_table6.extra_envs=null",
            f"nrnh_table6.extra_overrides=['algo.hidden_sizes=[{width},{width}]']", f"hydra.run.dir={out}"]
    t0 = time.perf_counter()
    subprocess.run([sys.executable, str(ROOT / "train.py"), *args], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def results_of(out: Path, seeds: list[int]) -> dict:
    """Pooled evaluation success and the windowed training-success curve of one width's runs."""
    wins = n = 0
    curves = []
    for s in seeds:
        run = out / "runs" / f"table6_NRNH-AR_s{s}"
        ev = json.loads((run / "summary.json").read_text())["eval"]
        wins += round(ev["success_rate"] * ev["n"])
        n += ev["n"]
        success = json.loads((run / "phase_curves.json").read_text())["drl"]["episode_success"]
        curves.append([sum(success[max(0, i - WINDOW + 1): i + 1]) / len(success[max(0, i - WINDOW + 1): i + 1])
                       for i in range(len(success))])
    mean_curve = [statistics.fmean(c[i] for c in curves) for i in range(min(map(len, curves)))]
    reach = next((i + 1 for i, v in enumerate(mean_curve) if i + 1 >= WINDOW and v >= 0.9), None)
    lo, hi = wilson_interval(wins, n)
    return {"success_rate": wins / n, "success_ci": [lo, hi], "n": n, "train_curve": mean_curve,
            "episodes_to_90": reach}


def nets(width: int) -> tuple[NRNHDRLLoss, TensorDict]:
    spec = Bounded(-1.0, 1.0, shape=(1,))
    example = TensorDict({"observation": torch.zeros(OBS_DIM), "action": torch.zeros(1)}, batch_size=[])
    twin = build_twin_nets(spec, [width, width], example)
    return NRNHDRLLoss(twin.actor, twin.critic, twin.real_actor, twin.real_critic), example


def decision_cost(width: int, cnn2_path: Path) -> dict:
    loss, example = nets(width)
    actor_flops = count_flops(loss.actor, lambda: loss.actor(example.clone()))
    cnn2, record = load_model(cnn2_path)
    h, w = record.get("input_size") or (150, 150)
    cnn2_flops = count_flops(cnn2, lambda: cnn2(torch.zeros(1, 1, h, w)))
    params = sum(p.numel() for p in loss.actor.parameters())
    return {"actor_flops": actor_flops, "actor_params": params, "cnn2_flops": cnn2_flops}


def updates_per_second(width: int, updates: int = 200) -> float:
    """Critic + actor steps of eq. 12 on random batches of 32 (the phase's real loss module and Adam)."""
    loss, _ = nets(width)
    batch = TensorDict({"observation": torch.rand(32, OBS_DIM), "action": torch.rand(32, 1) * 2 - 1,
                        ("next", "observation"): torch.rand(32, OBS_DIM), ("next", "reward"): torch.rand(32, 1),
                        ("next", "terminated"): torch.zeros(32, 1, dtype=torch.bool),
                        ("next", "done"): torch.zeros(32, 1, dtype=torch.bool)}, batch_size=[32])
    critic_opt = torch.optim.Adam(loss.critic.parameters(), 1e-3)
    actor_opt = torch.optim.Adam(loss.actor.parameters(), 1e-3)
    t0 = time.perf_counter()
    for k in range(updates):
        out = loss(batch)
        critic_opt.zero_grad()
        out["loss_critic"].backward()
        critic_opt.step()
        if k % 2 == 0:
            actor_opt.zero_grad()
            loss(batch)["loss_actor"].backward()
            actor_opt.step()
        loss.soft_update()
    return updates / (time.perf_counter() - t0)


def width_panel(ax: object, rows: list[dict], ylabel: str, title: str) -> None:
    """Success (with its Wilson interval) against hidden width, log2 axis."""
    ax.errorbar([r["width"] for r in rows], [r["success_rate"] for r in rows],
                yerr=[[r["success_rate"] - r["success_ci"][0] for r in rows],
                      [r["success_ci"][1] - r["success_rate"] for r in rows]], marker="o", capsize=4)
    ax.set_xscale("log", base=2)
    ax.set(xlabel="hidden width (actor and critics [w, w])", ylabel=ylabel, ylim=(0, 1.05), title=title)


def two_panels() -> tuple[object, object, object]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8))
    return fig, left, right


def save_figure(fig: object, path: Path) -> None:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot(rows: list[dict], path: Path) -> None:
    fig, left, right = two_panels()
    width_panel(left, rows, "evaluation success (95 % Wilson)", "NRNH-AR, car arena (a)")
    for r in rows:
        right.plot(range(1, len(r["train_curve"]) + 1), r["train_curve"], label=f"w = {r['width']}")
    right.set(xlabel="DRL episode", ylabel=f"training success ({WINDOW}-ep. window)", ylim=(0, 1.05))
    right.legend()
    save_figure(fig, path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models-dir", required=True, help="folder with cnn2.pt (a perception run)")
    parser.add_argument("--widths", type=int, nargs="+", default=[32, 64, 128, 256])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--episodes", type=int, default=60)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", default="results/efficiency")
    args = parser.parse_args()
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    print(f"load average {os.getloadavg()[0]:.2f}, {os.cpu_count()} cores", flush=True)
    rows = []
    for width in args.widths:
        wall = run_width(width, args.seeds, args.episodes, args.models_dir, out / f"w{width}")
        rows.append({"width": width, "wall_s": wall, **results_of(out / f"w{width}", args.seeds),
                     **decision_cost(width, Path(args.models_dir) / "cnn2.pt")})
        print(f"width {width}: done in {wall:.0f} s", flush=True)
    torch.set_num_threads(1)
    speeds: dict[int, list[float]] = {w: [] for w in args.widths}
    for _ in range(args.repeats):
        for w in args.widths:
            speeds[w].append(updates_per_second(w))
    for r in rows:
        r["updates_per_s"] = statistics.median(speeds[r["width"]])
    lines = [f"| width | actor params | actor FLOPs / decision | eval success (n, 95 % CI) | DRL episodes to 90 % "
             f"({WINDOW}-ep. window) | DRL updates/s (1 thread) | wall s ({len(args.seeds)} seeds) |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lo, hi = r["success_ci"]
        reach = r["episodes_to_90"] if r["episodes_to_90"] is not None else f"not within {args.episodes}"
        lines.append(f"| {r['width']} | {r['actor_params']:,} | {r['actor_flops']:,} | {r['success_rate']:.2f} "
                     f"({r['n']}, [{lo:.2f}, {hi:.2f}]) | {reach} | {r['updates_per_s']:.0f} | {r['wall_s']:.0f} |")
    lines.append(f"\nCNN2 (runs only when the car is blocked): {rows[0]['cnn2_flops']:,} FLOPs per decision.")
    (out / "efficiency.md").write_text("\n".join(lines) + "\n")
    (out / "efficiency.json").write_text(json.dumps(rows, indent=1) + "\n")
    plot(rows, out / "efficiency.png")
    print("\n".join(lines))
    if any(math.isnan(r["success_rate"]) for r in rows):
        raise SystemExit("a width has no result")


if __name__ == "__main__":
    main()
