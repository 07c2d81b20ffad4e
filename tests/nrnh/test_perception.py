"""Perception: seeded datasets from the simulator, CNN shapes and sizes, a tiny training run, the job's config."""

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.models.cnn import CNN1, CNN2, build_model, load_model, load_weights, model_record, parameter_count
from nrnh_torchrl.nrnh.perception.config import parse_perception
from nrnh_torchrl.nrnh.perception.data import DriveConfig, build_collision_dataset, build_target_dataset
from nrnh_torchrl.nrnh.perception.training import confusion_matrix, evaluate, train_classifier
from nrnh_torchrl.nrnh.vision import concat_views, jitter, single_views
from tests.conftest import CONF, compose_cfg

torch.set_num_threads(1)
PARAMS = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "car_static_a.yaml"))["params"]
QUICK = DriveConfig(episode_steps=20, max_env_steps=4000)


def test_collision_dataset_is_fixed_by_its_seed():
    a = build_collision_dataset(PARAMS, 8, seed=3, cfg=QUICK)
    b = build_collision_dataset(PARAMS, 8, seed=3, cfg=QUICK)
    c = build_collision_dataset(PARAMS, 8, seed=4, cfg=QUICK)
    assert a["views"].shape == (8, 3, 150, 150) and a["views"].dtype == np.uint8
    for key in a:
        assert np.array_equal(a[key], b[key])
    assert not np.array_equal(a["pose"], c["pose"])
    # balanced over the four cases, labels agree with Table 1 on the stored bits, front always blocked
    assert np.bincount(a["label"], minlength=4).tolist() == [2, 2, 2, 2]
    table = {(0, 1, 0): 0, (0, 1, 1): 1, (1, 1, 0): 2, (1, 1, 1): 3}
    assert [table[tuple(bits)] for bits in a["bits"].tolist()] == a["label"].tolist()
    assert len({tuple(p) for p in a["pose"].round(3).tolist()}) == 8  # no repeated pose


def test_target_dataset_is_fixed_by_its_seed_and_labelled_by_visible_pixels():
    a = build_target_dataset(PARAMS, 10, seed=5, cfg=QUICK)
    b = build_target_dataset(PARAMS, 10, seed=5, cfg=QUICK)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert a["image"].shape == (10, 150, 150)
    assert np.bincount(a["label"]).tolist() == [5, 5]
    assert np.all(a["pixels"][a["label"] == 1] >= 100) and np.all(a["pixels"][a["label"] == 0] == 0)


def test_cnn2_is_table_2():
    model = CNN2()
    assert model(torch.rand(2, 1, 150, 150)).shape == (2, 4)
    convs = [m for m in model.modules() if isinstance(m, torch.nn.Conv2d)]
    assert [(c.in_channels, c.out_channels, c.kernel_size) for c in convs] == [(1, 32, (3, 3)), (32, 64, (2, 2))]
    fcs = [m for m in model.modules() if isinstance(m, torch.nn.Linear)]
    assert [(f.in_features, f.out_features) for f in fcs] == [(36 * 36 * 64, 120), (120, 4)]
    assert parameter_count(model) == (9 * 32 + 32) + (4 * 32 * 64 + 64) + (36 * 36 * 64 * 120 + 120) + (120 * 4 + 4)
    assert CNN2(input_size=(50, 50))(torch.rand(1, 1, 50, 50)).shape == (1, 4)
    with pytest.raises(ValueError, match="too small"):
        CNN2(input_size=(4, 4))


def test_cnn1_is_mobilenet_v3_small_sized():
    # the reference MobileNetV3-small (RGB, 1000 classes) has 2,542,856 parameters
    assert parameter_count(CNN1(in_channels=3, n_classes=1000)) == 2_542_856
    model = CNN1().eval()
    assert model(torch.rand(3, 1, 150, 150)).shape == (3, 2)
    assert parameter_count(CNN1(width=0.5)) < parameter_count(model) / 2


def test_weights_round_trip_and_local_init_file(tmp_path):
    model = build_model("cnn1", width=0.5)
    path = tmp_path / "cnn1.pt"
    torch.save(model_record(model, "cnn1", {"width": 0.5}, (150, 150)), path)
    loaded, record = load_model(path)
    assert record["input_size"] == [150, 150] and not loaded.training
    x = torch.rand(2, 1, 150, 150)
    assert torch.equal(loaded(x), model.eval()(x))
    # an RGB state dict with another head: the first conv is folded to gray, the head is skipped
    rgb = CNN1(in_channels=3, n_classes=1000, width=0.5)
    torch.save(rgb.state_dict(), tmp_path / "rgb.pt")
    target = CNN1(width=0.5)
    report = load_weights(target, tmp_path / "rgb.pt")
    assert "classifier.3.weight" in report["skipped"]
    first = next(k for k in report["loaded"] if k.endswith("weight"))
    assert torch.allclose(target.state_dict()[first], rgb.state_dict()[first].sum(1, keepdim=True))
    with pytest.raises(ValueError, match="not known"):
        build_model("resnet")


def test_concat_views_places_left_front_right_side_by_side():
    views = torch.zeros(3, 150, 150, dtype=torch.uint8)
    views[0], views[1], views[2] = 30, 120, 240
    full = concat_views(views, size=None)
    assert full.shape == (1, 150, 450)
    assert full[0, 0, 0] == pytest.approx(30 / 255) and full[0, 0, 449] == pytest.approx(240 / 255)
    small = concat_views(views.expand(4, 3, 150, 150))
    assert small.shape == (4, 1, 150, 150)
    assert small[0, 0, :, :50].mean() == pytest.approx(30 / 255, abs=1e-5)
    assert small[0, 0, :, 100:].mean() == pytest.approx(240 / 255, abs=1e-5)
    assert single_views(views).shape == (3, 1, 150, 150)


def test_jitter_is_seeded_and_keeps_range():
    x = torch.rand(6, 1, 20, 20)
    a, b = jitter(x, torch.Generator().manual_seed(1)), jitter(x, torch.Generator().manual_seed(1))
    assert torch.equal(a, b) and a.min() >= 0 and a.max() <= 1 and not torch.equal(a, x)


def test_a_small_training_run_beats_chance_on_held_out_views():
    train = build_collision_dataset(PARAMS, 48, seed=11, cfg=QUICK)
    test = build_collision_dataset(PARAMS, 32, seed=12, cfg=QUICK)

    def prep(v):
        return concat_views(v, (50, 50))

    torch.manual_seed(0)
    model = CNN2(input_size=(50, 50))
    result = train_classifier(model, torch.from_numpy(train["views"]), torch.from_numpy(train["label"]), prep,
                              epochs=12, lr=1e-3, batch_size=16, seed=0)
    assert result.epoch_loss[-1] < result.epoch_loss[0]
    metrics = evaluate(model, torch.from_numpy(test["views"]), torch.from_numpy(test["label"]), prep, 4)
    assert metrics["accuracy"] > 0.45  # chance is 0.25 on the balanced four cases
    assert np.asarray(metrics["confusion"]).sum() == 32


def test_confusion_matrix_rows_are_truth():
    m = confusion_matrix(np.array([0, 0, 1, 2]), np.array([0, 1, 1, 1]), 3)
    assert m.tolist() == [[1, 1, 0], [0, 1, 0], [0, 1, 0]]


def test_perception_phase_composes_and_its_mistakes_are_named():
    cfg = compose_cfg(["phase=perception", "env=car_static_a"])
    assert cfg.job == "perception" and cfg.perception.cnn2.dataset_size == 623 and cfg.perception.cnn2.epochs == 50
    settings = parse_perception(OmegaConf.to_container(cfg.perception, resolve=True))
    assert settings.seed == cfg.seed and settings.cnn2.input_size == (150, 150)
    for key, value, message in [
        ("cnn2.epochs", -1, "perception.cnn2.epochs=-1 is invalid"),
        ("cnn1.lr", 0, "perception.cnn1.lr=0 is invalid"),
        ("cnn2.size_sweep", "big", "perception.cnn2.size_sweep='big' is invalid"),
        ("collect.forward_prob", 2.0, "perception.collect.forward_prob=2.0 is invalid"),
        ("cnn1.augment", "yes", "perception.cnn1.augment='yes' is invalid"),
    ]:
        bad = compose_cfg(["phase=perception", "env=car_static_a", f"perception.{key}={value}"])
        with pytest.raises(ConfigError, match=message.replace("[", r"\[")):
            parse_perception(OmegaConf.to_container(bad.perception, resolve=True))


def test_perception_job_refuses_a_non_car_env():
    from nrnh_torchrl.jobs import JOBS

    cfg = compose_cfg(["phase=perception", "env=spherenav_stage1"])
    with pytest.raises(ConfigError, match="phase=perception needs a car env"):
        JOBS.get("perception")(cfg)


def test_perception_job_writes_weights_metrics_and_plots(tmp_path, capsys):
    from nrnh_torchrl.nrnh.perception.job import run_perception
    from nrnh_torchrl.nrnh.transforms import CollisionCaseEncoder, TargetDetector

    overrides = ["perception.collect.episode_steps=20", "perception.cnn2.dataset_size=16",
                 "perception.cnn2.test_size=8", "perception.cnn2.epochs=2", "perception.cnn2.size_sweep=[8]",
                 "perception.cnn2.input_size=[50,50]", "perception.cnn1.dataset_size=12", "perception.cnn1.test_size=8",
                 "perception.cnn1.epochs=2", "perception.cnn1.width=0.25", "perception.cnn1.input_size=[64,64]"]
    cfg = compose_cfg(["phase=perception", "env=car_static_a", *overrides])
    settings = parse_perception(OmegaConf.to_container(cfg.perception, resolve=True))
    metrics = run_perception(PARAMS, settings, tmp_path, "car_static_a")
    for name in ("cnn1.pt", "cnn2.pt", "metrics.json", "confusion_cnn1.json", "confusion_cnn2.json",
                 "confusion_cnn1.png", "confusion_cnn2.png", "training_curves.png", "loss_vs_size.png",
                 "datasets/cnn2_train.npz", "datasets/cnn1_test.npz"):
        assert (tmp_path / name).is_file(), name
    assert [row["size"] for row in metrics["size_sweep"]] == [8, 16]
    assert np.asarray(metrics["cnn2"]["test"]["confusion"]).sum() == 8
    assert len(metrics["cnn1"]["epoch_loss"]) == 2
    assert "CNN2" in capsys.readouterr().out
    # the saved weights plug straight into the transforms
    assert CollisionCaseEncoder(tmp_path / "cnn2.pt").model(torch.rand(1, 1, 50, 50)).shape == (1, 4)
    assert TargetDetector(tmp_path / "cnn1.pt").input_size == (64, 64)
    # a second run reuses the stored datasets instead of driving again
    again = parse_perception({**OmegaConf.to_container(cfg.perception, resolve=True), "dataset_dir": str(tmp_path)})
    assert run_perception(PARAMS, again, tmp_path / "again", "car_static_a")["cnn2"]["train_size"] == 16
