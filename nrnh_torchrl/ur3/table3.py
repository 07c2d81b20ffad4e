"""``+experiment=ur3_table3``: train Q-learning, SARSA, DQN and Deep SARSA on UR3 reach over seeds; write Table 3.

Each run goes through the ordinary training pipeline (its own folder under ``<run dir>/runs``) with the env's
episode log switched on; the best training episode's path is then smoothed and timed (``nrnh_torchrl.ur3.smoothing``).
Budgets are Table 3's episode counts: tabular methods run exactly that many episodes, the DRL methods that many
times ``env.params.max_steps`` frames (episodes that leave A_search early make their count larger).
"""

from __future__ import annotations

import copy
import json
import logging
import time
from collections.abc import Callable, Mapping
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from nrnh_torchrl.core.checkpoint import CheckpointManager
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.ur3.learning_curves import write_learning_curves
from nrnh_torchrl.ur3.smoothing import path_report
from nrnh_torchrl.ur3.solutions import best_solution, read_episodes
from nrnh_torchrl.ur3.table3_report import plot_paths, write_tables

log = logging.getLogger(__name__)
CONF_DIR = Path(__file__).resolve().parents[2] / "conf"


def algo_config(method: str) -> DictConfig:
    """``conf/algo/<method>.yaml`` as Hydra composes it (inside a Hydra app, or standalone in tests)."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    overrides = [f"algo={method}"]
    if GlobalHydra.instance().is_initialized():
        return compose(config_name="train", overrides=overrides).algo
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF_DIR)):
        return compose(config_name="train", overrides=overrides).algo


def run_config(cfg: DictConfig, method: str, seed: int, episodes: int, run_dir: Path,
               target_seed: int | None = None) -> DictConfig:
    """The job's config turned into one training run of ``method`` with ``seed`` and the episode log on (and the
    target drawn from ``target_seed`` when given)."""
    job = cfg.ur3_table3
    run = copy.deepcopy(cfg)
    OmegaConf.set_struct(run, False)
    run.job = "train"
    run.seed = int(seed)
    if target_seed is not None:
        run.env.params.target_seed = int(target_seed)
    algo = algo_config(method)
    OmegaConf.set_struct(algo, False)
    run.algo = OmegaConf.merge(algo, (job.get("algo_overrides") or {}).get(method) or {})
    if run.algo.kind == "tabular":
        run.algo.episodes = int(episodes)
    else:
        run.train.total_frames = int(episodes) * int(run.env.params.max_steps)
    run.env.params.episode_log = str(run_dir / "episodes_seed{seed}.jsonl")
    return run


def _check(job: Mapping) -> None:
    methods, seeds, episodes = list(job["methods"]), list(job["seeds"]), dict(job["episodes"])
    if not methods or not seeds:
        raise ConfigError(f"ur3_table3.methods={methods!r} / seeds={seeds!r} are invalid; expected non-empty lists")
    targets = job.get("target_seeds", [0])
    if not targets or not all(isinstance(t, int) and not isinstance(t, bool) and t >= 0 for t in targets) \
            or len(set(targets)) != len(targets):
        raise ConfigError(f"ur3_table3.target_seeds={targets!r} is invalid; expected a non-empty list of distinct "
                          "integers >= 0")
    missing = [m for m in methods if not isinstance(episodes.get(m), int) or episodes[m] < 1]
    if missing:
        raise ConfigError(f"ur3_table3.episodes needs an integer >= 1 for {', '.join(missing)}; got {episodes!r}")


def seed_row(method: str, seed: int, summary: Mapping, run_dir: Path, job: Mapping,
             target_seed: int = 0) -> tuple[dict, dict | None]:
    """One per-run row of Table 3 and the raw/smoothed paths of its best solution (None if it has none)."""
    row = {"method": method, "seed": seed, "target_seed": target_seed, "episodes": int(summary["episodes"]),
           "frames": int(summary["frames"]),
           "train_wall_s": float(summary["wall_time_s"]), "eval_success_rate": summary["eval"]["success_rate"],
           "run_dir": str(run_dir)}
    sol = best_solution(read_episodes(run_dir / f"episodes_seed{seed}.jsonl"))
    if sol is None:
        return row, None
    smoothing, execution = dict(job["smoothing"]), dict(job["execution"])
    report, smooth = path_report(sol.path, **smoothing, **execution)
    row.update({"best_episode": sol.episode, "best_wall_s": sol.wall_s, "points": sol.points,
                "delta_pct": sol.delta_pct, "target": sol.target.tolist(), **report.as_dict()})
    return row, {"raw": sol.path, "smooth": smooth.points, "target": sol.target,
                 "caption": f"seed {seed}, δ {sol.delta_pct:.2f} %"}


def _finished_or_run(run: Callable[..., dict], cfg: DictConfig, run_dir: Path) -> dict:
    """A run of the table: its summary when it finished earlier (the job can be re-run into the same
    ``output_dir`` to fill in what is missing), its continuation when it was killed, else a fresh run."""
    if (run_dir / "summary.json").is_file():
        return json.loads((run_dir / "summary.json").read_text())
    if CheckpointManager(run_dir).list():
        cfg.resume = str(run_dir)
    return run(cfg, run_dir=run_dir)


def ur3_table3_job(cfg: DictConfig) -> dict:
    from nrnh_torchrl.core.pipeline import run
    from nrnh_torchrl.core.run_logger import hydra_run_dir

    job = OmegaConf.to_container(cfg.ur3_table3, resolve=True)
    _check(job)
    out = Path(job.get("output_dir") or hydra_run_dir())
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rows, best_paths, logs = [], {}, {}
    targets = list(job.get("target_seeds", [0]))
    for method in job["methods"]:
        for seed in job["seeds"]:
            for target in targets:
                # target 0 (the env's default) keeps the folder name of a single-target table
                run_dir = out / "runs" / (f"{method}_s{seed}" if target == 0 else f"{method}_s{seed}_t{target}")
                cfg_run = run_config(cfg, method, seed, job["episodes"][method], run_dir, target)
                summary = _finished_or_run(run, cfg_run, run_dir)
                row, paths = seed_row(method, int(seed), summary, run_dir, job, int(target))
                rows.append(row)
                logs.setdefault(method, []).append(run_dir / f"episodes_seed{seed}.jsonl")
                log.info("ur3_table3 %s seed %s target %s: delta %s %%, points %s", method, seed, target,
                         row.get("delta_pct"), row.get("points"))
                if paths is not None and (method not in best_paths or row["delta_pct"] < best_paths[method][0]):
                    best_paths[method] = (row["delta_pct"], paths)
    wall = time.perf_counter() - t0
    ex = job["execution"]
    notes = [
        "Ours: PyBullet kinematic UR3 (DH URDF, damped least-squares IK), 2-core CPU; paper: Gazebo + ROS.",
        "Box sizes, start point and target (env.params.target_seed) are not in the paper (environment notes §3).",
        "Best solution: the training episode whose path comes closest to the target (smallest δ, then fewest "
        "points); its path is cut at that point. Time = wall-clock seconds from the training env's creation "
        "to the end of that episode.",
        f"Times default / B-spline: the raw and the B-spline path ({job['smoothing']}) executed through IK with "
        f"TCP speed <= {ex['v_max']} m/s and tangential and normal acceleration <= {ex['a_max']} m/s² "
        "(the raw path stops at every corner).",
        f"Whole job: {wall:.0f} s wall time.",
    ]
    md, js = write_tables(out, rows, notes, {"wall_time_s": wall, "config": job})
    png = plot_paths(out / "paths_3d.png", {m: paths for m, (_, paths) in best_paths.items()})
    curves = write_learning_curves(out, logs)
    print(md.read_text(), flush=True)
    log.info("wrote %s, %s, %s, %s", md, js, png, ", ".join(map(str, curves)))
    return {"table_md": str(md), "table_json": str(js), "plot": str(png), "curves": [str(c) for c in curves],
            "rows": rows, "wall_time_s": wall}
