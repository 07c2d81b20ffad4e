"""The tri-fold job: ``python train.py`` on a car env — perception, then ``pipeline.phases`` in order, then a summary.

Each phase hands its networks to the next (:class:`TwinNets`), shares one experience buffer, is evaluated
deterministically on separate seeds, and writes ``<run dir>/phases/<n>_<phase>.pt`` atomically. ``resume=<run
dir>`` skips the phases already written and restarts the interrupted one from the previous phase's checkpoint.
``summary.json`` holds the final evaluation and, per phase, the paper's Table 4 quantities.
"""

from __future__ import annotations

import json
import logging
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from omegaconf import DictConfig, OmegaConf
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers import RandomSampler
from torchrl.envs import TransformedEnv

from nrnh_torchrl.core.checkpoint import atomic_save, load_checkpoint
from nrnh_torchrl.core.config_check import check_config
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.learner import set_threads
from nrnh_torchrl.core.rng import rng_state, seed_everything, set_rng_state
from nrnh_torchrl.core.run_logger import make_logger, run_lock
from nrnh_torchrl.core.summary import write_summary
from nrnh_torchrl.nrnh.handover import TwinNets, build_twin_nets
from nrnh_torchrl.nrnh.learning_level import level_for
from nrnh_torchrl.nrnh.phases import PHASE_LOSSES, PhaseResult, phase_parts, run_phase
from nrnh_torchrl.nrnh.trifold_env import car_env_config, case_key, make_car_env
from nrnh_torchrl.nrnh.trifold_eval import evaluate_car, reaction_delay_ms
from nrnh_torchrl.nrnh.trifold_perception import perception_models
from nrnh_torchrl.nrnh.trifold_report import phase_table

log = logging.getLogger(__name__)
PHASE_DIR = "phases"
CONFIG_FILE = "trifold_config.json"
CANONICAL = ("ssl", "usl", "drl")


def _validate(plain: Mapping) -> list[str]:
    env, algo, pipe = plain["env"], plain["algo"], plain["pipeline"]
    if env.get("family") != "car":
        raise ConfigError(f"the tri-fold pipeline runs on the car envs (car_static_a, car_static_b, car_static_c, "
                          f"car_dynamic / dynamic); got env={env.get('name')!r}")
    phases = list(pipe["phases"])
    bad = [p for p in phases if p not in pipe or not isinstance(pipe[p], Mapping)]
    if not phases or bad:
        raise ConfigError(f"pipeline.phases={phases!r} is invalid; allowed: a non-empty list of "
                          f"{', '.join(CANONICAL)}" + (f" ({bad} have no pipeline.<phase> settings)" if bad else ""))
    for p in phases:
        if pipe[p].get("loss") not in PHASE_LOSSES:
            raise ConfigError(f"pipeline.{p}.loss={pipe[p].get('loss')!r} is invalid; "
                              f"allowed: {', '.join(PHASE_LOSSES)}")
    pretraining = [p for p in phases if pipe[p]["loss"] != "drl"]
    if algo.get("action_space") == "discrete" and pretraining:
        raise ConfigError(f"algo={algo['name']!r} cannot use the SSL/USL networks (one Q network over discrete "
                          f"actions, no actor); run it as the DRL phase alone: pipeline.phases=[drl]")
    if algo["name"] != "nrnh" and algo.get("kind") not in ("offpolicy", "trifold"):
        raise ConfigError(f"algo={algo['name']!r} (kind {algo.get('kind')!r}) cannot be the DRL phase; "
                          "allowed: nrnh, ddpg, td3, sac, dqn")
    return phases


def _previous(first: str) -> str | None:
    i = CANONICAL.index(first) if first in CANONICAL else 0
    return CANONICAL[i - 1] if i > 0 else None


def _newest_phase_ckpt(root: Path, phase: str) -> Path | None:
    found = sorted(root.glob(f"**/{PHASE_DIR}/*_{phase}.pt"), key=lambda p: p.stat().st_mtime)
    return found[-1] if found else None


def _init_weights(pipe: Mapping, phases: list[str]) -> Path | None:
    """The checkpoint to warm-start from: ``init_from``, else (``require_init``) the newest of the previous phase."""
    init = pipe.get("init_from")
    if init:
        path = Path(init).expanduser()
        if path.is_dir():
            files = sorted((path / PHASE_DIR).glob("*.pt")) if (path / PHASE_DIR).is_dir() else []
            if not files:
                raise ConfigError(f"init_from={init!r}: no phase checkpoints in {path / PHASE_DIR}")
            path = files[-1]
        if not path.is_file():
            raise ConfigError(f"init_from={init!r} does not exist; expected a phase checkpoint or a run dir")
        return path
    if not pipe.get("require_init"):
        return None
    prev = _previous(phases[0])
    found = _newest_phase_ckpt(Path("outputs"), prev) if prev else None
    if found is None:
        raise ConfigError(f"phase={phases[0]} warm-starts from a {prev} checkpoint, and none was found under "
                          f"outputs/**/{PHASE_DIR}/*_{prev}.pt; run `python train.py phase={prev} env=...` first "
                          "or pass init_from=<phase checkpoint or run dir>")
    return found


def _load_nets(nets: TwinNets, path: Path) -> None:
    state = load_checkpoint(path)
    if "nets" not in state:
        raise ConfigError(f"{path} holds no tri-fold networks (it was written by a stock DRL phase)")
    try:
        nets.load_state_dict(state["nets"])
    except (RuntimeError, ValueError) as exc:
        raise ConfigError(f"{path} does not fit these networks (algo.hidden_sizes or env observation differ): "
                          f"{str(exc).splitlines()[0]}") from exc
    log.info("tri-fold networks loaded from %s", path)


def _replay(size: int) -> TensorDictReplayBuffer:
    return TensorDictReplayBuffer(storage=LazyTensorStorage(int(size)), sampler=RandomSampler())


def _phase_batch(spec: Mapping, algo: Mapping) -> int:
    return int(spec["batch_size"]) if spec["loss"] != "drl" else int(algo["batch_size"])


def _start(cfg: DictConfig, run_dir: Path | None) -> tuple[dict, Path, list[Path]]:
    """Plain config, run dir and the phase checkpoints already written (when resuming)."""
    from nrnh_torchrl.core.run_logger import hydra_run_dir, refuse_occupied_run_dir

    if cfg.get("resume"):
        run_dir = Path(str(cfg.resume)).expanduser()
        if run_dir.is_file():
            run_dir = run_dir.parent.parent
        config = run_dir / CONFIG_FILE
        if not config.is_file():
            raise ConfigError(f"resume={cfg.resume!r}: {config} does not exist (not a tri-fold run dir)")
        plain = json.loads(config.read_text())
        plain["resume"] = str(cfg.resume)
        return plain, run_dir, sorted((run_dir / PHASE_DIR).glob("*.pt"))
    run_dir = Path(run_dir) if run_dir is not None else hydra_run_dir()
    plain = OmegaConf.to_container(cfg, resolve=True)
    refuse_occupied_run_dir(run_dir)
    return plain, run_dir, []


def trifold_job(cfg: DictConfig, run_dir: Path | None = None) -> dict:
    """Run (or resume) the phases of ``cfg.pipeline``; returns the summary also written to ``summary.json``."""
    plain, run_dir, done = _start(cfg, run_dir)
    check_config(plain)
    phases = _validate(plain)
    algo, seed = plain["algo"], int(plain["seed"])
    init = _init_weights(plain["pipeline"], phases) if not done else plain.get("init_path")
    if not done:  # written once every start-up check has passed: a refused config leaves no run behind
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / CONFIG_FILE).write_text(json.dumps(plain, indent=1))
    set_threads(plain["threads"])
    seed_everything(seed)
    t0 = time.perf_counter()
    cnn2 = perception_models(plain)
    env_cfg = car_env_config(plain["env"], algo.get("action_space", "continuous"), cnn2)
    train_env = make_car_env(env_cfg, plain.get("reward"), seed, cnn2)
    eval_seed = seed + int(plain["eval"]["seed_offset"])
    eval_env = make_car_env(env_cfg, plain.get("reward"), eval_seed, cnn2)
    logger = make_logger(plain["logger"], run_dir, f"{plain['env']['name']}_trifold_{algo['name']}_s{seed}")
    try:
        with run_lock(run_dir):
            return _run_phases(plain, run_dir, done, phases, init, train_env, eval_env, cnn2, logger, t0)
    finally:
        logger.close()
        for env in (train_env, eval_env):
            if not env.is_closed:
                env.close()


def _run_phases(plain: dict, run_dir: Path, done: list[Path], phases: list[str], init: Path | None, train_env: object,
                eval_env: object, cnn2: Path | None, logger: object, t0: float) -> dict:
    pipe, algo, seed = plain["pipeline"], plain["algo"], int(plain["seed"])
    continuous = algo.get("action_space", "continuous") != "discrete"
    nets = build_twin_nets(train_env.action_spec, algo["hidden_sizes"], train_env.fake_tensordict()) \
        if continuous else None
    replay = _replay(pipe["buffer_size"])
    if not done:
        plain["init_path"] = None if init is None else str(init)
        (run_dir / CONFIG_FILE).write_text(json.dumps(plain, indent=1))
    if init is not None and nets is not None:
        _load_nets(nets, init)
    pretrained = init is not None
    results: list[dict] = []
    for path in done:  # resume: the phases already finished
        state = load_checkpoint(path)
        results.append(state["result"])
        if nets is not None and "nets" in state:
            nets.load_state_dict(state["nets"])
        replay.load_state_dict(state["replay"])
        set_rng_state(state["rng"])
        pretrained = pretrained or state["result"]["name"] != "drl"
    eval_episodes, eval_seed = int(plain["eval"]["episodes"]), seed + int(plain["eval"]["seed_offset"])
    steps_so_far = sum(r["steps"] for r in results)

    def log_fn(metrics: dict, step: int) -> None:
        logger.log(metrics, step=step)

    parts = None
    for i, name in enumerate(phases[len(done):], start=len(done)):
        spec = {**pipe[name], "actions": list(plain["env"]["params"]["actions"])}
        parts = phase_parts(name, spec, nets, algo, train_env, case_key(cnn2), pretrained)
        level = level_for(spec["level"])
        log.info("phase %d: %s (%s)", i + 1, name, spec["loss"] if spec["loss"] != "drl" else algo["name"])
        result: PhaseResult = run_phase(name, spec, train_env, parts, level, replay, _phase_batch(spec, algo),
                                        log_fn, steps_so_far)
        steps_so_far += result.steps
        result.reaction_delay_ms = reaction_delay_ms(eval_env, parts.eval_policy, eval_seed)
        last = i == len(phases) - 1
        n_eval = eval_episodes if last else int(pipe.get("phase_eval_episodes") or eval_episodes)
        evaluation = evaluate_car(eval_env, parts.eval_policy, n_eval, eval_seed)
        record = {**result.to_dict(), "algo": algo["name"] if spec["loss"] == "drl" else spec["loss"],
                  "eval": evaluation}
        results.append(record)
        log_fn({f"{name}/eval_success_rate": evaluation["success_rate"]}, steps_so_far)
        state = {"format": 1, "result": record, "replay": replay.state_dict(), "rng": rng_state(),
                 "config": plain, "phase": name}
        if spec["loss"] != "drl" or algo["name"] == "nrnh":
            state["nets"] = nets.state_dict()
        else:
            state["loss"] = parts.loss.state_dict()
        atomic_save(state, run_dir / PHASE_DIR / f"{i + 1}_{name}.pt")
        pretrained = pretrained or spec["loss"] != "drl"
    final = results[-1]["eval"]
    summary = {
        "env": plain["env"]["name"], "algo": algo["name"], "reward": (plain.get("reward") or {}).get("name"),
        "seed": seed, "pipeline": "trifold", "phases": [r["name"] for r in results],
        "init_from": None if init is None else str(init),
        "perception": {"cnn2_in_loop": cnn2 is not None, "cnn2": None if cnn2 is None else str(cnn2)},
        "frames": steps_so_far, "episodes": sum(r["episodes"] for r in results),
        "updates": sum(r["updates"] for r in results), "eval": final,
        "phase_results": [{k: v for k, v in r.items() if k not in ("level_history", "episode_returns",
                                                                  "episode_success")} for r in results],
        "checkpoints": [f"{PHASE_DIR}/{i + 1}_{r['name']}.pt" for i, r in enumerate(results)],
        "wall_time_s": time.perf_counter() - t0, "run_dir": str(run_dir), "resumed_from": plain.get("resume"),
    }
    curves = {r["name"]: {"level": r["level_history"], "episode_returns": r["episode_returns"],
                          "episode_success": r["episode_success"]} for r in results}
    (run_dir / "phase_curves.json").write_text(json.dumps(curves))
    write_summary(run_dir, summary)
    print(phase_table(summary), flush=True)
    return summary



@contextmanager
def saved_agent(state: Mapping, cnn2: Path | None, seed: int) -> Iterator[tuple[TransformedEnv, object]]:
    """A saved tri-fold agent (the state of ``phases/<n>_drl.pt`` with NRNH-AR's DRL loss) on its env seeded with
    ``seed``: (env, deterministic policy), with CNN2 (the weights at ``cnn2``) classifying the views in the loop,
    or the simulator's collision case when ``cnn2`` is None. The env is closed on leaving."""
    plain = state["config"]
    algo = plain["algo"]
    if "nets" not in state:
        raise ConfigError("the saved phase holds no tri-fold networks (it was written by a stock DRL phase)")
    env_cfg = car_env_config(plain["env"], algo.get("action_space", "continuous"), cnn2)
    env = make_car_env(env_cfg, plain.get("reward"), seed, cnn2)
    try:
        nets = build_twin_nets(env.action_spec, algo["hidden_sizes"], env.fake_tensordict())
        nets.load_state_dict(state["nets"])
        spec = {**plain["pipeline"]["drl"], "actions": list(plain["env"]["params"]["actions"])}
        parts = phase_parts("drl", spec, nets, algo, env, case_key(cnn2), pretrained=True)
        yield env, parts.eval_policy
    finally:
        env.close()


def evaluate_saved_agent(state: Mapping, cnn2: Path | None, episodes: int, seed: int) -> dict:
    """Deterministic episodes of a saved tri-fold agent (:func:`saved_agent`): those of :func:`evaluate_car` from
    ``seed``."""
    with saved_agent(state, cnn2, seed) as (env, policy):
        return evaluate_car(env, policy, episodes, seed, outcomes=True)
