"""A hyperparameter search: an Optuna study whose trials are ordinary training runs (``python search.py``).

A search preset (``conf/search/*.yaml``) names the base overrides of ``train.py``, the space
(:mod:`nrnh_torchrl.core.search_space`), the objective (a metric of ``summary.json``'s final evaluation, averaged
over ``search.seeds``), the number of trials and the sampler. Optuna is driven from here through its ask-and-tell
interface rather than through a Hydra sweeper plugin: ``hydra-optuna-sweeper`` pins optuna < 3.

Study folder (``search.study_dir``)::

    journal.log           Optuna's journal storage: every trial, shared by all workers of the study
    trial_0003/seed_1/    a trial's training run for one seed (summary.json, checkpoints, logs)
    trials.csv            every trial: number, state, value, parameters, run folder
    best.json             the best trial: value, parameters, and the train.py command that reruns it

Parallel and resumable. Any number of workers may run one study at once (each ``python search.py`` process is one;
``python search.py -m search.worker=0,1,2,3 hydra/launcher=local`` or ``=slurm`` starts four through Hydra's
launchers); the journal file is the only thing they share, and each worker draws from its own sampler seed
(``search.seed + search.worker``). A killed worker loses nothing: its trial stays RUNNING in the journal with its
run folders, and the next worker to start finds it (its folder lock is free), marks it failed, and queues its
parameters again under the same folder, where each seed's run resumes from its last checkpoint and each finished
seed is read back from its ``summary.json``.
"""

from __future__ import annotations

import csv
import fcntl
import json
import logging
import os
import shlex
import shutil
import statistics
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from nrnh_torchrl.core.checkpoint import CheckpointManager
from nrnh_torchrl.core.config_check import check_config
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.run_logger import LOCK_FILE, run_lock
from nrnh_torchrl.core.search_space import Param, check_keys, parse_space

log = logging.getLogger(__name__)

OBJECTIVES = {"eval.success_rate": "maximize", "eval.mean_return": "maximize", "eval.collision_rate": "minimize",
              "eval.timeout_rate": "minimize", "eval.mean_length": "minimize"}
SAMPLERS = ("tpe", "random")
DIRECTIONS = ("maximize", "minimize")

Compose = Callable[[list[str]], DictConfig]


def _setting(search: Mapping, key: str, ok: Callable[[Any], bool], allowed: str) -> Any:
    value = search.get(key)
    if not ok(value):
        raise ConfigError(f"search.{key}={value!r} is invalid; expected {allowed}")
    return value


def _is_int(v: Any, low: int) -> bool:
    return isinstance(v, int) and not isinstance(v, bool) and v >= low


class Study:
    """One search preset, checked, with its study folder; :meth:`run` works trials until the study has enough."""

    def __init__(self, search: Mapping, compose: Compose, study_dir: Path) -> None:
        self.name = _setting(search, "name", lambda v: isinstance(v, str) and v != "", "a non-empty string")
        self.base = [str(o) for o in _setting(search, "base", lambda v: isinstance(v, list | tuple), "a list of "
                                                                                                     "overrides")]
        self.objective = _setting(search, "objective", lambda v: v in OBJECTIVES, f"one of {', '.join(OBJECTIVES)}")
        direction = search.get("direction") or OBJECTIVES[self.objective]
        if direction not in DIRECTIONS:
            raise ConfigError(f"search.direction={direction!r} is invalid; allowed: {', '.join(DIRECTIONS)}")
        self.direction = direction
        self.trials = _setting(search, "trials", lambda v: _is_int(v, 1), "an integer >= 1")
        self.seeds = [int(s) for s in _setting(search, "seeds", lambda v: isinstance(v, list | tuple) and v and all(
            _is_int(s, 0) for s in v), "a non-empty list of integers >= 0")]
        self.sampler = _setting(search, "sampler", lambda v: v in SAMPLERS, f"one of {', '.join(SAMPLERS)}")
        self.seed = _setting(search, "seed", lambda v: _is_int(v, 0), "an integer >= 0")
        self.worker = _setting(search, "worker", lambda v: _is_int(v, 0), "an integer >= 0")
        self.params: list[Param] = parse_space(search.get("space"))
        self.compose = compose
        self.dir = Path(study_dir)
        self._check_trial_configs()

    def _check_trial_configs(self) -> None:
        """Before any simulator starts: every searched key exists, and a trial at each range's low end (or first
        choice) and at each high end passes the training config's own checks."""
        check_keys(self.params, self.compose(self.base), self.base)
        for pick in (Param.first, _last):
            cfg = self.compose(self.trial_overrides({p.key: pick(p) for p in self.params}))
            check_config(OmegaConf.to_container(cfg, resolve=True))

    def trial_overrides(self, values: Mapping[str, Any]) -> list[str]:
        return self.base + [p.override(values[p.key]) for p in self.params]

    # ------------------------------------------------------------------ running
    def run(self) -> dict:
        """Run trials until the study holds ``search.trials`` finished ones; return the best (see best.json)."""
        import optuna

        optuna.logging.set_verbosity(optuna.logging.WARNING)
        self.dir.mkdir(parents=True, exist_ok=True)
        storage = optuna.storages.JournalStorage(
            optuna.storages.journal.JournalFileBackend(str(self.dir / "journal.log")))
        seed = self.seed + self.worker
        sampler = (optuna.samplers.TPESampler(seed=seed) if self.sampler == "tpe"
                   else optuna.samplers.RandomSampler(seed=seed))
        study = optuna.create_study(study_name=self.name, storage=storage, direction=self.direction, sampler=sampler,
                                    load_if_exists=True)
        self._requeue_stale(study)
        while _finished(study) < self.trials:
            self._one_trial(study)
        return self._write_results(study)

    def _requeue_stale(self, study: Any) -> None:
        """Trials left RUNNING by a killed worker (their folder lock is free): failed, and queued again."""
        from optuna.trial import TrialState

        for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
            folder = t.user_attrs.get("run_folder")
            if folder is None or _lock_held(self.dir / folder):
                continue
            log.warning("trial %d of a stopped worker: queued again, resuming in %s", t.number, folder)
            study.tell(t.number, state=TrialState.FAIL)
            study.enqueue_trial(t.params, user_attrs={"run_folder": folder}, skip_if_exists=False)

    def _one_trial(self, study: Any) -> None:
        from optuna.trial import TrialState

        trial = study.ask()
        folder = self.dir / trial.user_attrs.get("run_folder", f"trial_{trial.number:04d}")
        trial.set_user_attr("run_folder", folder.name)
        overrides = self.trial_overrides({p.key: p.suggest(trial) for p in self.params})
        trial.set_user_attr("overrides", overrides)
        try:
            with run_lock(folder):
                values = [self._run_seed(overrides, folder / f"seed_{s}", s) for s in self.seeds]
        except ConfigError as exc:  # a sampled combination the training config refuses: this trial only
            trial.set_user_attr("error", str(exc))
            study.tell(trial, state=TrialState.FAIL)
            log.warning("trial %d refused: %s", trial.number, exc)
            return
        value = statistics.fmean(values)
        trial.set_user_attr("seed_values", values)
        study.tell(trial, value)
        log.info("trial %d: %s = %.4f (seeds %s) with %s", trial.number, self.objective, value, self.seeds,
                 " ".join(overrides[len(self.base):]))
        self._write_results(study)

    def _run_seed(self, overrides: list[str], run_dir: Path, seed: int) -> float:
        """The objective of one seed's run: read back when finished, resumed when checkpointed, else trained."""
        from nrnh_torchrl.core.pipeline import run

        summary_path = run_dir / "summary.json"
        if summary_path.is_file():
            summary = json.loads(summary_path.read_text())
        elif run_dir.is_dir() and CheckpointManager(run_dir).list():
            summary = run(self.compose([f"resume={run_dir}"]))
        else:
            if run_dir.is_dir():  # stopped before its first checkpoint: nothing in it to keep
                shutil.rmtree(run_dir)
            summary = run(self.compose([*overrides, f"seed={seed}"]), run_dir=run_dir)
        return float(_select(summary, self.objective))

    # ------------------------------------------------------------------ results
    def _write_results(self, study: Any) -> dict:
        from optuna.trial import TrialState

        trials = study.get_trials(deepcopy=False)
        keys = [p.key for p in self.params]
        rows = [{"number": t.number, "state": t.state.name, "value": t.value,
                 **{k: t.params.get(k) for k in keys}, "run_folder": t.user_attrs.get("run_folder")}
                for t in trials]
        _atomic_write(self.dir / "trials.csv", _csv(rows, ["number", "state", "value", *keys, "run_folder"]))
        done = [t for t in trials if t.state == TrialState.COMPLETE]
        best: dict = {"study": self.name, "objective": self.objective, "direction": self.direction,
                      "seeds": self.seeds, "trials_complete": len(done)}
        if done:
            top = study.best_trial
            best |= {"trial": top.number, "value": top.value, "seed_values": top.user_attrs.get("seed_values"),
                     "params": top.params, "overrides": top.user_attrs["overrides"],
                     "command": "python train.py " + " ".join(shlex.quote(o) for o in top.user_attrs["overrides"])}
        _atomic_write(self.dir / "best.json", json.dumps(best, indent=2) + "\n")
        return best


def _last(p: Param) -> Any:
    return p.choices[-1] if p.kind == "categorical" else (int(p.high) if p.kind == "int" else p.high)


def _finished(study: Any) -> int:
    """Trials that count towards ``search.trials``: complete ones, and those the training config refused (a
    trial failed because its worker stopped is queued again and does not count)."""
    from optuna.trial import TrialState

    return sum(1 for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.FAIL))
               if t.state == TrialState.COMPLETE or "error" in t.user_attrs)


def _lock_held(folder: Path) -> bool:
    """Whether a live process holds ``folder``'s run lock (``flock`` dies with its process)."""
    path = folder / LOCK_FILE
    if not path.is_file():
        return False
    with open(path, "a+") as fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return True
        fcntl.flock(fh, fcntl.LOCK_UN)
    return False


def _select(summary: Mapping, dotted: str) -> Any:
    node: Any = summary
    for part in dotted.split("."):
        node = node[part]
    return node


def _csv(rows: list[dict], fields: list[str]) -> str:
    import io

    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=fields, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def search_job(cfg: DictConfig) -> dict:
    """``python search.py``: the study of ``cfg.search`` in ``cfg.search.study_dir``, trials composed from
    ``conf/train.yaml`` through Hydra's compose API."""
    from hydra import compose

    search = OmegaConf.to_container(cfg.search, resolve=True)
    study = Study(search, lambda overrides: compose(config_name="train", overrides=overrides),
                  Path(search.get("study_dir") or f"outputs/search/{search.get('name')}").resolve())
    best = study.run()
    print(json.dumps(best, indent=2), flush=True)
    return best
