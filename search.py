"""Search hyperparameters: ``python search.py [search=stage1_sac] [search.trials=N]`` (conf/search/).

Each trial is a ``train.py`` run; the study (Optuna, journal storage) lives in ``search.study_dir`` and is shared by
every worker started on it, locally or through Hydra's launchers:
``python search.py -m search.worker=0,1 hydra/launcher=local``.
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig


@hydra.main(version_base="1.3", config_path="conf", config_name="search")
def main(cfg: DictConfig) -> None:
    from nrnh_torchrl.core.cli import run_or_exit
    from nrnh_torchrl.core.study import search_job

    run_or_exit(search_job, cfg)


if __name__ == "__main__":
    main()
