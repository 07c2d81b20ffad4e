"""The ``perception`` job: ``python train.py phase=perception env=car_static_a``.

Collects the two databases in the selected car arena (train and held-out sets from disjoint seeds), trains CNN2 on
the first η collision samples and, for the loss-against-database-size curve, again on each ``size_sweep`` prefix,
trains CNN1 on the target views, and writes into ``<run dir>/<perception.out_dir>/``: the weights (``cnn2.pt``,
``cnn1.pt``, atomically, loadable with :func:`nrnh_torchrl.models.cnn.load_model` or straight into the
transforms), ``metrics.json``, ``confusion_cnn{1,2}.{json,png}``, ``loss_vs_size.png``, ``training_curves.png``
and the datasets (``datasets/*.npz``).
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from nrnh_torchrl.core.checkpoint import atomic_save
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.rng import seed_everything
from nrnh_torchrl.models.cnn import build_model, load_weights, model_record, parameter_count
from nrnh_torchrl.nrnh.perception.config import NetSettings, PerceptionSettings, parse_perception
from nrnh_torchrl.nrnh.perception.data import (
    build_collision_dataset,
    build_target_dataset,
    class_counts,
    load_dataset,
    save_dataset,
)
from nrnh_torchrl.nrnh.perception.report import (
    CNN1_CLASSES,
    CNN2_CLASSES,
    confusion_png,
    curves_png,
    results_table,
    size_sweep_png,
    write_json,
)
from nrnh_torchrl.nrnh.perception.training import evaluate, train_classifier
from nrnh_torchrl.nrnh.vision import concat_views, jitter, single_views

log = logging.getLogger(__name__)
CAR_ENV_ID = "CarSearch-v0"


def perception_job(cfg: DictConfig) -> dict:
    from nrnh_torchrl.core.run_logger import hydra_run_dir

    plain = OmegaConf.to_container(cfg, resolve=True)
    settings = parse_perception(plain.get("perception"))
    env_cfg = plain["env"]
    if env_cfg.get("id") != CAR_ENV_ID:
        raise ConfigError(f"phase=perception needs a car env (env=car_static_a, car_static_b, car_static_c, "
                          f"car_dynamic); got env={env_cfg.get('name')!r} (id {env_cfg.get('id')!r})")
    return run_perception(env_cfg["params"], settings, hydra_run_dir() / settings.out_dir, env_cfg["name"])


def _datasets(env_params: Mapping[str, Any], s: PerceptionSettings, out: Path) -> dict[str, dict[str, np.ndarray]]:
    """Train / test sets of both networks: loaded from ``dataset_dir`` if given, else collected (and saved)."""
    cnn2_size = max(s.cnn2.dataset_size, *s.cnn2.size_sweep) if s.cnn2.size_sweep else s.cnn2.dataset_size
    plan: dict[str, tuple[Callable, int, int, bool]] = {
        "cnn2_train": (build_collision_dataset, cnn2_size, s.seed, s.cnn2.balance),
        "cnn2_test": (build_collision_dataset, s.cnn2.test_size, s.seed + s.test_seed_offset, s.cnn2.balance),
        "cnn1_train": (build_target_dataset, s.cnn1.dataset_size, s.seed, s.cnn1.balance),
        "cnn1_test": (build_target_dataset, s.cnn1.test_size, s.seed + s.test_seed_offset, s.cnn1.balance),
    }
    data = {}
    for name, (builder, n, seed, balance) in plan.items():
        path = out / "datasets" / f"{name}.npz"
        if s.dataset_dir is not None:
            source = Path(s.dataset_dir).expanduser() / "datasets" / f"{name}.npz"
            if not source.is_file():
                raise ConfigError(f"perception.dataset_dir={s.dataset_dir!r}: {source} does not exist")
            loaded = load_dataset(source)
            if len(loaded["label"]) < n:
                raise ConfigError(f"perception.dataset_dir: {source} holds {len(loaded['label'])} samples, {n} needed")
            data[name] = {k: v[:n] for k, v in loaded.items()}
        else:
            log.info("collecting %s: %d samples (seed %d)", name, n, seed)
            data[name] = builder(env_params, n, seed, s.collect, balance)
        save_dataset(path, data[name])
    return data


def _train(arch: str, net: NetSettings, kwargs: dict, train: Mapping[str, np.ndarray], test: Mapping[str, np.ndarray],
           key: str, preprocess: Callable, n_classes: int, seed: int, augment: Callable | None = None
           ) -> tuple[torch.nn.Module, dict]:
    torch.manual_seed(seed)
    model = build_model(arch, **kwargs)
    loaded = load_weights(model, net.init_weights) if net.init_weights else None
    x, y = torch.from_numpy(train[key]), torch.from_numpy(train["label"])
    result = train_classifier(model, x, y, preprocess, epochs=net.epochs, lr=net.lr, batch_size=net.batch_size,
                              seed=seed, augment=augment)
    test_metrics = evaluate(model, torch.from_numpy(test[key]), torch.from_numpy(test["label"]), preprocess, n_classes)
    metrics = {
        "arch": arch, "kwargs": kwargs, "parameters": parameter_count(model), "train_size": int(len(y)),
        "epochs": net.epochs, "lr": net.lr, "batch_size": net.batch_size, "augment": augment is not None,
        "epoch_loss": result.epoch_loss,
        "epoch_accuracy": result.epoch_accuracy,
        "final_train_loss": result.epoch_loss[-1] if result.epoch_loss else float("nan"),
        "train_seconds": result.seconds, "test": test_metrics,
        "class_counts": {"train": class_counts(train["label"], n_classes),
                         "test": class_counts(test["label"], n_classes)},
        "init_weights": None if loaded is None else {"path": net.init_weights, "loaded": len(loaded["loaded"]),
                                                     "skipped": loaded["skipped"]},
    }
    return model, metrics


def _prefix(data: Mapping[str, np.ndarray], n: int) -> dict[str, np.ndarray]:
    return {k: v[:n] for k, v in data.items()}


def run_perception(env_params: Mapping[str, Any], s: PerceptionSettings, out: Path, env_name: str) -> dict:
    """Collect, train, evaluate and report both networks; returns the metrics written to ``metrics.json``."""
    torch.set_num_threads(s.threads)
    seed_everything(s.seed)
    out.mkdir(parents=True, exist_ok=True)
    data = _datasets(env_params, s, out)
    cnn2_in = s.cnn2.input_size

    def o_co(views: torch.Tensor) -> torch.Tensor:
        return concat_views(views, cnn2_in)

    def view(images: torch.Tensor) -> torch.Tensor:
        return single_views(images, s.cnn1.input_size)

    cnn2_kwargs = {"input_size": list(cnn2_in), "n_classes": 4}
    cnn2_train = _prefix(data["cnn2_train"], s.cnn2.dataset_size)
    log.info("training CNN2 on %d samples for %d epochs", s.cnn2.dataset_size, s.cnn2.epochs)
    # Mirroring O_co would swap left and right (C_c 2 <-> 3), so CNN2's augmentation is brightness only.
    cnn2_augment = functools.partial(jitter, flip=False) if s.cnn2.augment else None
    cnn2, m2 = _train("cnn2", s.cnn2, cnn2_kwargs, cnn2_train, data["cnn2_test"], "views", o_co, 4, s.seed,
                      cnn2_augment)
    atomic_save(model_record(cnn2, "cnn2", cnn2_kwargs, cnn2_in, input="o_co", classes=list(CNN2_CLASSES),
                             test_accuracy=m2["test"]["accuracy"]), out / "cnn2.pt")

    sweep = []
    for size in sorted(set(s.cnn2.size_sweep) | {s.cnn2.dataset_size}):
        if size == s.cnn2.dataset_size:
            m = m2
        else:
            log.info("CNN2 size sweep: %d samples", size)
            _, m = _train("cnn2", s.cnn2, cnn2_kwargs, _prefix(data["cnn2_train"], size), data["cnn2_test"], "views",
                          o_co, 4, s.seed, cnn2_augment)
        sweep.append({"size": size, "train_loss": m["final_train_loss"], "min_train_loss": min(m["epoch_loss"] or [0]),
                      "test_loss": m["test"]["loss"], "test_accuracy": m["test"]["accuracy"],
                      "train_seconds": m["train_seconds"]})

    cnn1_kwargs = {"in_channels": 1, "n_classes": 2, "width": s.cnn1.width}
    log.info("training CNN1 on %d samples for %d epochs", s.cnn1.dataset_size, s.cnn1.epochs)
    cnn1, m1 = _train("cnn1", s.cnn1, cnn1_kwargs, data["cnn1_train"], data["cnn1_test"], "image", view, 2, s.seed,
                      jitter if s.cnn1.augment else None)
    atomic_save(model_record(cnn1, "cnn1", cnn1_kwargs, s.cnn1.input_size, input="view", classes=list(CNN1_CLASSES),
                             test_accuracy=m1["test"]["accuracy"]), out / "cnn1.pt")

    metrics = {"env": env_name, "seed": s.seed, "cnn2": m2, "cnn1": m1, "size_sweep": sweep if len(sweep) > 1 else []}
    write_json(out / "metrics.json", metrics)
    for key, classes, m in (("cnn2", CNN2_CLASSES, m2), ("cnn1", CNN1_CLASSES, m1)):
        write_json(out / f"confusion_{key}.json", {"classes": list(classes), "matrix": m["test"]["confusion"],
                                                  "accuracy": m["test"]["accuracy"], "n": m["test"]["n"]})
        confusion_png(m["test"]["confusion"], classes, f"{key.upper()} held-out: {100 * m['test']['accuracy']:.1f} %",
                      out / f"confusion_{key}.png")
    curves_png({"CNN2": m2["epoch_loss"], "CNN1": m1["epoch_loss"]}, out / "training_curves.png")
    if metrics["size_sweep"]:
        size_sweep_png(sweep, out / "loss_vs_size.png")
    print(results_table(metrics), flush=True)
    return metrics
