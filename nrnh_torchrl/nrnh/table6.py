"""``+experiment=nrnh_table6``: the NRNH-AR paper's Table 6 comparison, Figs. 11–12 and Table 4, over seeds.

Each run is the ordinary command ``python train.py env=... algo=... pipeline.phases=[...] seed=...`` (in its own
folder under ``<out>/runs``), started ``workers`` at a time as subprocesses, so both cores work and any row can
be re-run by hand. CNN2 is trained once (or taken from ``models_dir``) and shared by every run.

``arenas`` (``+experiment=nrnh_arenas``) adds the paper's protocol across arenas: after the runs in the base arena,
each named arena runs its methods there; a method with ``init_from: <method>`` starts from the same seed's run of
that method in the base arena (``init_from=<its run dir>``), the others from scratch. ``path_figure`` draws one
agent's path in one arena from above (the paper's Fig. 8; :mod:`nrnh_torchrl.nrnh.arena_path`).
"""

from __future__ import annotations

import json
import logging
import subprocess
import sys
import time
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.nrnh.table6_report import write_report
from nrnh_torchrl.nrnh.trifold_perception import perception_models

log = logging.getLogger(__name__)
TRAIN_PY = Path(__file__).resolve().parents[2] / "train.py"
BASE_GROUP = "table6"


def arena_group(name: str) -> str:
    return f"arena_{name}"


def draw_path_figure(out: Path, job: Mapping, cnn2_dir: Path | None) -> Path:
    """``path_figure``: one deterministic episode of the named arena run's final agent (its first seed, on its
    evaluation seeds' first start), drawn from above and kept as JSON beside the figure."""
    import torch

    from nrnh_torchrl.nrnh.arena_path import agent_path, plot_path

    fig = job["path_figure"]
    seed = int(job["seeds"][0])
    run_dir = run_dir_of(out, arena_group(fig["arena"]), fig["method"], seed)
    final = sorted((run_dir / "phases").glob("*_drl.pt"))[-1]
    state = torch.load(final, map_location="cpu", weights_only=False)
    eval_seed = seed + int(state["config"]["eval"]["seed_offset"])
    path = agent_path(state, None if cnn2_dir is None else Path(cnn2_dir) / "cnn2.pt", eval_seed)
    (out / Path(fig["file"]).with_suffix(".json")).write_text(json.dumps(path, indent=1))
    env = job["arenas"][fig["arena"]]["env"]
    outcome = "finds the target" if path["found"] else "does not find the target"
    return plot_path(path, out / fig["file"], f"{fig['method']} (seed {seed}) in {env}: {outcome} in "
                                              f"{path['steps']} macro actions")


def _value(v: object) -> str:
    return json.dumps(v, separators=(",", ":")) if isinstance(v, list | dict) else str(v)


def _flatten(prefix: str, d: Mapping) -> list[str]:
    out = []
    for k, v in d.items():
        if isinstance(v, Mapping):
            out += _flatten(f"{prefix}.{k}", v)
        else:
            out.append(f"{prefix}.{k}={_value(v)}")
    return out


def run_dir_of(out: Path, group: str, method: str, seed: int) -> Path:
    """Where one run of the job lives."""
    return (Path(out) / "runs" / f"{group}_{method}_s{seed}").resolve()


def run_overrides(job: Mapping, method: str, env: str, seed: int, run_dir: Path, cnn2_dir: Path | None,
                  logger: str) -> list[str]:
    """The train.py overrides of one Table-6 run (a method with ``init_from`` starts from the same seed's run of
    that method in the base arena, which lives beside ``run_dir``)."""
    spec = job["methods"][method]
    algo = spec["algo"]
    args = [f"env={env}", f"algo={algo}", f"pipeline.phases=[{','.join(spec['phases'])}]", f"seed={seed}",
            f"logger={logger}", f"pipeline.drl.budget.episodes={int(job['drl_episodes'])}",
            f"eval.episodes={int(job['eval_episodes'])}", f"hydra.run.dir={run_dir}"]
    args += _flatten("algo", job["algo_overrides"].get(algo) or {})
    args += [str(a) for a in spec.get("overrides") or []]
    args += [str(a) for a in job.get("extra_overrides") or []]
    if spec.get("init_from"):
        args.append(f"init_from={run_dir_of(run_dir.parent.parent, BASE_GROUP, spec['init_from'], seed)}")
    if cnn2_dir is None:
        args.append("pipeline.perception.cnn2_in_loop=false")
    else:
        args.append(f"pipeline.perception.models_dir={cnn2_dir}")
    return args


def _run(args: list[str], log_path: Path) -> int:
    log_path.parent.mkdir(parents=True, exist_ok=True)
    with open(log_path, "w") as fh:
        return subprocess.run([sys.executable, str(TRAIN_PY), *args], stdout=fh, stderr=subprocess.STDOUT).returncode


def _check(job: Mapping) -> None:
    if not job["seeds"] or not job["methods"]:
        raise ConfigError("nrnh_table6.seeds and nrnh_table6.methods must be non-empty")
    unknown = [m for m in job.get("run_methods") or [] if m not in job["methods"]]
    if unknown:
        raise ConfigError(f"nrnh_table6.run_methods names unknown methods {unknown}; allowed: {list(job['methods'])}")
    for name, spec in (job["extra_envs"] or {}).items():
        if spec["method"] not in job["methods"]:
            raise ConfigError(f"nrnh_table6.extra_envs.{name}.method={spec['method']!r} is not one of "
                              f"{list(job['methods'])}")
    base = job.get("run_methods") or list(job["methods"])
    for name, spec in (job.get("arenas") or {}).items():
        unknown = [m for m in spec["methods"] if m not in job["methods"]]
        if unknown:
            raise ConfigError(f"nrnh_table6.arenas.{name}.methods names unknown methods {unknown}; allowed: "
                              f"{list(job['methods'])}")
    for name, spec in job["methods"].items():
        source = spec.get("init_from")
        if source is not None and source not in base:
            raise ConfigError(f"nrnh_table6.methods.{name}.init_from={source!r} is not a method run in the base "
                              f"arena; allowed: {base}")
    fig = job.get("path_figure")
    if fig and (fig["arena"] not in (job.get("arenas") or {})
                or fig["method"] not in job["arenas"][fig["arena"]]["methods"]):
        raise ConfigError(f"nrnh_table6.path_figure names arena {fig['arena']!r} / method {fig['method']!r}, which "
                          "the job does not run; allowed: an arena of nrnh_table6.arenas and one of its methods")
    if fig and job["methods"][fig["method"]]["algo"] != "nrnh":
        raise ConfigError(f"nrnh_table6.path_figure.method={fig['method']!r} trains algo="
                          f"{job['methods'][fig['method']]['algo']!r}; the path is drawn for a tri-fold agent: "
                          "allowed: a method with algo nrnh")
    if int(job["workers"]) < 1:
        raise ConfigError(f"nrnh_table6.workers={job['workers']!r} is invalid; expected an integer >= 1")


def nrnh_table6_job(cfg: DictConfig) -> dict:
    from nrnh_torchrl.core.run_logger import hydra_run_dir

    plain = OmegaConf.to_container(cfg, resolve=True)
    job = plain["nrnh_table6"]
    _check(job)
    out = Path(job.get("output_dir") or hydra_run_dir())
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if job.get("models_dir"):
        cnn2_dir = Path(job["models_dir"]).expanduser()
    elif plain["pipeline"]["perception"]["cnn2_in_loop"]:
        cnn2_dir = perception_models(plain).parent
    else:
        cnn2_dir = None
    base_env = plain["env"]["name"]
    methods = job.get("run_methods") or list(job["methods"])
    runs = [(m, base_env, s, BASE_GROUP) for m in methods for s in job["seeds"]]
    runs += [(spec["method"], spec["env"], s, name) for name, spec in (job["extra_envs"] or {}).items()
             for s in job["seeds"]]
    # the second wave: the other arenas, whose transferred methods start from the first wave's runs
    arena_runs = [(m, spec["env"], s, arena_group(name)) for name, spec in (job.get("arenas") or {}).items()
                  for m in spec["methods"] for s in job["seeds"]]
    commands = {}

    def one(run: tuple[str, str, int, str]) -> tuple[tuple, int]:
        method, env, seed, group = run
        run_dir = run_dir_of(out, group, method, int(seed))
        args = run_overrides(job, method, env, int(seed), run_dir, cnn2_dir, plain["logger"]["backend"])
        commands[run] = "python train.py " + " ".join(args)
        if (run_dir / "summary.json").is_file():
            return run, 0  # finished earlier: the job can be re-run to fill in what is missing
        if (run_dir / "trifold_config.json").is_file():  # started and killed: it continues where it stopped
            args = [f"resume={run_dir}", f"hydra.run.dir={run_dir}"]
        code = _run(args, run_dir / "stdout.log")
        log.info("nrnh_table6 %s %s seed %s -> exit %d", group, method, seed, code)
        return run, code

    with ThreadPoolExecutor(max_workers=int(job["workers"])) as pool:
        codes = dict(pool.map(one, runs))
        ready = [r for r in arena_runs if not job["methods"][r[0]].get("init_from")
                 or codes.get((job["methods"][r[0]]["init_from"], base_env, r[2], BASE_GROUP)) == 0]
        codes |= dict(pool.map(one, ready))
        codes |= {r: -1 for r in arena_runs if r not in ready}  # its base-arena run failed
    failed = [r for r, c in codes.items() if c != 0]
    wall = time.perf_counter() - t0
    report = write_report(out, job, runs + arena_runs, commands, wall, cnn2_dir)
    fig = job.get("path_figure")
    if fig and codes.get((fig["method"], job["arenas"][fig["arena"]]["env"], job["seeds"][0],
                          arena_group(fig["arena"]))) == 0:
        report["path_figure"] = str(draw_path_figure(out, job, cnn2_dir))
    if failed:
        raise RuntimeError(f"nrnh_table6: {len(failed)} runs failed (see their stdout.log): {failed}")
    print(Path(report["table_md"]).read_text(), flush=True)
    return report
