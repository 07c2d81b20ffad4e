"""Warm-up fine-tuning (thesis §3.5.2): evaluate zero-shot, fine-tune in the target env, evaluate on fresh seeds.

Fine-tuning is the training loop itself (:class:`OffPolicyPhase`) on the target configuration, started from
the checkpoint's learner (weights, optimiser states, update counter) and observation statistics, for
``gradient_steps`` updates at the checkpoint's update-to-data ratio (or ``utd_ratio``). No random-action
warm-up: updates start on the first collected batch. ``replay_start=empty`` starts from an empty buffer (the
published code); ``filled`` first collects ``fill_frames`` transitions with the loaded policy's exploration.
The fine-tuned checkpoint is kept in ``<out>/warm_up/<id>/checkpoints``.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Mapping
from pathlib import Path

from torchrl.collectors import Collector
from torchrl.envs.utils import ExplorationType

from nrnh_torchrl.core.envs import make_env, obs_normalizer
from nrnh_torchrl.core.offpolicy import OffPolicyPhase
from nrnh_torchrl.core.rng import seed_everything
from nrnh_torchrl.core.run_logger import MetricLogger
from nrnh_torchrl.evaluation.batched import spare_envs
from nrnh_torchrl.evaluation.config_eval import WarmUpTask, entry_fields, evaluate_policy, write_trajectories
from nrnh_torchrl.evaluation.critic_guided import selection_policy
from nrnh_torchrl.evaluation.policy_io import LoadedCheckpoint, resolve_checkpoint, restore_agent
from nrnh_torchrl.evaluation.suites import SuiteEntry

WARM_UP_DIR = "warm_up"


def finetune_config(ckpt_cfg: Mapping, entry: SuiteEntry, settings: Mapping) -> dict:
    """The checkpoint's training config retargeted: the entry's env, its training seed, the warm-up budget."""
    cfg = copy.deepcopy(dict(ckpt_cfg))
    utd = float(settings.get("utd_ratio") or cfg["train"]["utd_ratio"])
    frames = math.ceil(int(settings["gradient_steps"]) / utd)
    cfg["env"], cfg["seed"] = entry.env, int(entry.train_seed)
    cfg["device"] = "cpu"  # the suites fine-tune on the CPU, also an agent trained on a GPU
    cfg["train"].update(total_frames=frames, frames_per_batch=int(settings["frames_per_batch"]), init_random_frames=0,
                        utd_ratio=utd, checkpoint_every_frames=frames + 1, keep_checkpoints=1,
                        save_replay_buffer=False, progress_bar=False,
                        # the configured rates, also for an agent trained with annealed ones (lr_schedule.py)
                        lr_schedule="constant",
                        # the suite's protocol draws every scene afresh, also for an agent trained with replay
                        failed_scene_replay=None)
    cfg["eval"]["every_frames"] = frames + 1  # no periodic evaluation; before/after are done here
    if settings.get("fast_losses") is not None:  # the same losses on a faster path (algorithms/fast_losses.py)
        cfg["algo"]["fast_losses"] = bool(settings["fast_losses"])
    return cfg


def fill_replay(phase: OffPolicyPhase, frames: int) -> int:
    """Collect ``frames`` transitions with the loaded policy's exploration into the phase's replay buffer."""
    fpb = int(phase.cfg["train"]["frames_per_batch"])
    # endless collector, left before it ends: an exhausted collector closes the env the phase trains on next
    collector = Collector(phase.train_env, phase.parts.explore_policy, frames_per_batch=fpb, total_frames=-1,
                          exploration_type=ExplorationType.RANDOM)
    collected = 0
    try:
        for batch in collector:
            phase._store(batch)  # the loop's own storing (selection of replay keys, batch post-processing)
            collected += batch.numel()
            if collected >= frames:
                break
    finally:
        collector.shutdown(close_env=False)
    return len(phase.replay)


def fine_tune(
    ckpt: LoadedCheckpoint, entry: SuiteEntry, settings: Mapping, run_dir: Path
) -> tuple[OffPolicyPhase, dict]:
    """Fine-tune a fresh copy of the checkpoint's agent on ``entry``: (trained phase, fine-tuning facts).

    The phase's eval env is seeded with the entry's fresh "after" seed and left open for the caller.
    """
    cfg = finetune_config(ckpt.config, entry, settings)
    seed_everything(int(entry.train_seed))
    agent = restore_agent(ckpt, entry.env, int(entry.train_seed), freeze_obs_norm=not settings["update_obs_norm"])
    after_env = make_env(entry.env, cfg.get("reward"), int(entry.after_seed), cfg["obs_norm"])
    phase = OffPolicyPhase(cfg, run_dir, agent.env, after_env, agent.parts, MetricLogger(None), agent.term_names)
    phase.learner.updates = start_updates = agent.learner.updates
    t0 = time.perf_counter()
    try:
        filled = fill_replay(phase, int(settings["fill_frames"])) if settings["replay_start"] == "filled" else 0
        phase.run(final_eval=False)
    except BaseException:
        after_env.close()
        raise
    finally:
        if not agent.env.is_closed:
            agent.env.close()
    facts = {"gradient_steps": phase.learner.updates - start_updates, "frames": phase.progress.frames,
             "episodes": phase.progress.episodes, "replay_start": settings["replay_start"], "fill_frames": filled,
             "utd_ratio": cfg["train"]["utd_ratio"],
             # relative to the suite's output folder, so the results stay valid wherever it is moved
             "checkpoint": str(phase.ckpts.list()[-1].relative_to(run_dir.parent.parent)),
             "wall_time_s": time.perf_counter() - t0}
    return phase, facts


def run_warm_up_task(task: WarmUpTask) -> dict:
    """Zero-shot evaluation, fine-tuning, and evaluation on fresh seeds of one configuration (a worker task)."""
    t0 = time.perf_counter()
    entry, out = task.entry, Path(task.out_dir)
    ckpt = resolve_checkpoint(task.checkpoint)
    agent = restore_agent(ckpt, entry.env, entry.seed, selection=task.selection)
    try:
        with spare_envs(entry.env, ckpt.config.get("reward"), task.envs_per_worker, task.episodes) as spares:
            before, before_traj = evaluate_policy(agent.env, agent.policy, task.episodes, entry.seed, task.rules,
                                                  agent.term_names, spares)
    finally:
        agent.env.close()
    phase, facts = fine_tune(ckpt, entry, task.settings, out / WARM_UP_DIR / entry.id)
    env = phase.eval_env
    try:
        src, dst = obs_normalizer(phase.train_env), obs_normalizer(env)
        if src is not None and dst is not None:
            dst.load_state_dict(src.state_dict())
            dst.freeze()
        with spare_envs(entry.env, ckpt.config.get("reward"), task.envs_per_worker, task.episodes) as spares:
            after_policy = selection_policy(phase.parts, task.selection)
            after, after_traj = evaluate_policy(env, after_policy, task.episodes, int(entry.after_seed),
                                                task.rules, phase.term_names, spares)
    finally:
        env.close()
    if task.save_trajectories:
        before["trajectories"] = write_trajectories(out, f"{entry.id}_before", before_traj)
        after["trajectories"] = write_trajectories(out, f"{entry.id}_after", after_traj)
    return {
        **entry_fields(entry), "before": before, "after": after, "fine_tune": facts,
        "delta_success_rate": after["success_rate"] - before["success_rate"],
        "delta_collision_rate": after["collision_rate"] - before["collision_rate"],
        "wall_time_s": time.perf_counter() - t0,
    }
