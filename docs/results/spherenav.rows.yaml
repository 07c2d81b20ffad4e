# Summary rows of docs/results/spherenav.md (the generator rebuilds the table between the
# "BEGIN GENERATED: summary" / "END GENERATED: summary" markers from this file).
# paper: the thesis's number (from the paper text seeds/spherenav-drl-navigation-thesis.txt, table named in `item`).
# source.file: relative to docs/. Rows with source: null have no kept artefact; their note is printed instead.
rows:
  - item: "Table 9, baseline DDPG with the published ground-contact bug: SR"
    paper: 0.0
    paper_text: "SR 0.0 %, CR 100 %, 50 steps, return −121.26"
    source: null
    note: "no kept artefact; rerun python train.py +experiment=table9_legacy"
    n: 100
    command: "python train.py +experiment=table9_legacy"
    section: "#table-9"

  - item: "Table 10, refined safety-aware DDPG, 50k frames: SR (seeds 1-3)"
    paper: 0.505
    paper_text: "SR 50.5 %, CR 100 %"
    source:
      file: table10/table10.md
      format: md_table
      table: 0
      row: {Algorithm: "DDPG"}
      column: "SR pooled [95 % Wilson]"
    command: "python -m nrnh_torchrl.spherenav.table10 outputs/table10 --workers 1  # after the runs of #obstacle-free-arena"
    section: "#obstacle-free-arena"

  - item: "Table 10, final reward, TD3, 20k frames: SR (seeds 1-3)"
    paper: 1.0
    paper_text: "SR 100 %, CR 0 %"
    source:
      file: table10/table10.md
      format: md_table
      table: 0
      row: {Algorithm: "TD3"}
      column: "SR pooled [95 % Wilson]"
    command: "python -m nrnh_torchrl.spherenav.table10 outputs/table10 --workers 1  # after the runs of #obstacle-free-arena"
    section: "#obstacle-free-arena"

  - item: "Table 10, final reward, SAC, 20k frames: SR (seeds 1-3)"
    paper: 1.0
    paper_text: "SR 100 %, CR 0 %"
    source:
      file: table10/table10.md
      format: md_table
      table: 0
      row: {Algorithm: "SAC"}
      column: "SR pooled [95 % Wilson]"
    command: "python -m nrnh_torchrl.spherenav.table10 outputs/table10 --workers 1  # after the runs of #obstacle-free-arena"
    section: "#obstacle-free-arena"

  - item: "Table 11, SAC on the controlled static scene: SR (seeds 1, 2)"
    paper: 1.0
    paper_text: "100 %"
    source:
      file: algo_selection_300k/algo_selection.md
      format: md_table
      table: 0
      row: {Metric: "Success, all seeds pooled [95 % Wilson]"}
      column: "SAC (ours)"
    n: 200
    command: "python train.py -m +experiment=algo_selection algo=sac env=spherenav_controlled_static seed=1,2"
    section: "#algo-static"

  - item: "Table 11, TD3 on the controlled static scene: SR (seeds 2, 3)"
    paper: 1.0
    paper_text: "100 %"
    source:
      file: algo_selection_300k/algo_selection.md
      format: md_table
      table: 0
      row: {Metric: "Success, all seeds pooled [95 % Wilson]"}
      column: "TD3 (ours)"
    n: 200
    command: "python train.py -m +experiment=algo_selection algo=td3 env=spherenav_controlled_static seed=2,3"
    section: "#algo-static"

  - item: "Table 12, SAC on the controlled dynamic scene: SR (seeds 1, 2)"
    paper: 1.0
    paper_text: "100 %"
    source:
      file: algo_selection_300k_dynamic/algo_selection.md
      format: md_table
      table: 0
      row: {Metric: "Success, all seeds pooled [95 % Wilson]"}
      column: "SAC (ours)"
    n: 200
    command: "python train.py -m +experiment=algo_selection algo=sac env=spherenav_controlled_dynamic seed=1,2"
    section: "#algo-dynamic"

  - item: "Table 12, TD3 on the controlled dynamic scene: SR (seeds 1–3)"
    paper: 1.0
    paper_text: "100 %"
    source:
      file: algo_selection_300k_dynamic/algo_selection.md
      format: md_table
      table: 0
      row: {Metric: "Success, all seeds pooled [95 % Wilson]"}
      column: "TD3 (ours)"
    n: 300
    command: "python train.py -m +experiment=algo_selection algo=td3 env=spherenav_controlled_dynamic seed=1,2,3"
    section: "#algo-dynamic"

  - item: "Table 13, SAC trained on the static scene: mean SR over UA–UD (seeds 1, 2)"
    paper: 0.6825
    paper_text: "0.6825"
    source:
      file: algo_selection_300k/algo_selection.md
      format: md_table
      table: 1
      row: {Scene: "**mean**"}
      column: "SAC SR"
    n: 800
    command: "python -m nrnh_torchrl.spherenav.algo_selection outputs/multirun/<date>/<time>"
    section: "#algo-static"

  - item: "Table 13, TD3 trained on the static scene: mean SR over UA–UD (seeds 2, 3)"
    paper: 0.1975
    paper_text: "0.1975"
    source:
      file: algo_selection_300k/algo_selection.md
      format: md_table
      table: 1
      row: {Scene: "**mean**"}
      column: "TD3 SR"
    n: 800
    command: "python -m nrnh_torchrl.spherenav.algo_selection outputs/multirun/<date>/<time>"
    section: "#algo-static"

  - item: "Table 13, SAC trained on the dynamic scene: mean SR over UA–UD (seeds 1, 2)"
    paper: 0.6825
    paper_text: "0.6825"
    source:
      file: algo_selection_300k_dynamic/algo_selection.md
      format: md_table
      table: 1
      row: {Scene: "**mean**"}
      column: "SAC SR"
    n: 800
    command: "python -m nrnh_torchrl.spherenav.algo_selection outputs/multirun/<date>/<time>"
    section: "#algo-dynamic"

  - item: "Table 13, TD3 trained on the dynamic scene: mean SR over UA–UD (seeds 1–3)"
    paper: 0.1975
    paper_text: "0.1975"
    source:
      file: algo_selection_300k_dynamic/algo_selection.md
      format: md_table
      table: 1
      row: {Scene: "**mean**"}
      column: "TD3 SR"
    n: 1200
    command: "python -m nrnh_torchrl.spherenav.algo_selection outputs/multirun/<date>/<time>"
    section: "#algo-dynamic"

  - item: "Table 14, stage 1, best stage-1 configuration (fresh re-test, seeds 1, 2, 6, 7 pooled)"
    paper: 0.81
    paper_text: "SR 0.81"
    source:
      file: stage1_retest/lidar_rate_nstep3_still_align_warm20k_20hz_safe_path.csv
      format: csv
      row: {final: "True"}
      pool: {rate: success_rate, n: n}
    command: "python train.py +experiment=stage1_best seed=1  # and 2, 6, 7; then python -m nrnh_torchrl.studies.retest <folder>"
    section: "#stage1-best"

  - item: "Table 14, stage 1 (gated curriculum, thesis networks)"
    paper: 0.81
    paper_text: "SR 0.81"
    source:
      file: curriculum_stages12/curriculum.md
      format: md_table
      table: 0
      row: {stage: "stage1"}
      column: "SR [95% CI]"
    n: 100
    command: "python train.py +experiment=curriculum_stages12 seed=3"
    section: "#curriculum-stages-1-2"

  - item: "Table 14, stage 2 (gated curriculum)"
    paper: 0.98
    paper_text: "SR 0.98"
    source:
      file: curriculum_stages12/curriculum.md
      format: md_table
      table: 0
      row: {stage: "stage2"}
      column: "SR [95% CI]"
    n: 100
    command: "python train.py +experiment=curriculum_stages12 seed=3"
    section: "#curriculum-stages-1-2"

  - item: "Table 14, stage 2 from the best stage-1 agent, seed 1 (fresh)"
    paper: 0.98
    paper_text: "SR 0.98"
    source:
      file: stage2_safe_path/fresh_s1.md
      format: md_table
      table: 0
      row: {Config: "TRAINED"}
      column: "SR"
    n_column: "n"
    command: "python train.py +experiment=stage2_from_stage1_20hz_safe_path seed=1 curriculum.start_from=<stage-1 run>/checkpoints/ckpt_0000075000.pt"
    section: "#stage2-from-best"

  - item: "Table 14, stage 2 from the best stage-1 agent, seed 2 (fresh)"
    paper: 0.98
    paper_text: "SR 0.98"
    source:
      file: stage2_safe_path/fresh_s2.md
      format: md_table
      table: 0
      row: {Config: "TRAINED"}
      column: "SR"
    n_column: "n"
    command: "python train.py +experiment=stage2_from_stage1_20hz_safe_path seed=2 curriculum.start_from=<stage-1 run>/checkpoints/ckpt_0000075000.pt"
    section: "#stage2-from-best"

  - item: "Table 14, stage 3 (fork of the stage-2 agent)"
    paper: 0.97
    paper_text: "SR 0.97"
    source:
      file: curriculum_stages36/curriculum.md
      format: md_table
      table: 0
      row: {stage: "stage3"}
      column: "SR [95% CI]"
    n: 100
    command: "python train.py +experiment=curriculum_stages36 seed=3 curriculum.start_from=<curriculum_stages12 run>/stage2"
    section: "#curriculum-stages-3-6"

  - item: "Table 14, stage 4 (fork of the stage-2 agent)"
    paper: 0.99
    paper_text: "SR 0.99"
    source:
      file: curriculum_stages36/curriculum.md
      format: md_table
      table: 0
      row: {stage: "stage4"}
      column: "SR [95% CI]"
    n: 100
    command: "python train.py +experiment=curriculum_stages36 seed=3 curriculum.start_from=<curriculum_stages12 run>/stage2"
    section: "#curriculum-stages-3-6"

  - item: "Table 14, stage 5 (fork of the stage-2 agent)"
    paper: 0.96
    paper_text: "SR 0.96"
    source:
      file: curriculum_stages36/curriculum.md
      format: md_table
      table: 0
      row: {stage: "stage5"}
      column: "SR [95% CI]"
    n: 100
    command: "python train.py +experiment=curriculum_stages36 seed=3 curriculum.start_from=<curriculum_stages12 run>/stage2"
    section: "#curriculum-stages-3-6"

  - item: "Table 14, stage 6 (fork of the stage-2 agent)"
    paper: 0.97
    paper_text: "SR 0.97"
    source:
      file: curriculum_stages36/curriculum.md
      format: md_table
      table: 0
      row: {stage: "stage6"}
      column: "SR [95% CI]"
    n: 100
    command: "python train.py +experiment=curriculum_stages36 seed=3 curriculum.start_from=<curriculum_stages12 run>/stage2"
    section: "#curriculum-stages-3-6"

  - item: "Table 14, stage 1, whole curriculum in one run (last gate evaluation)"
    paper: 0.81
    paper_text: "SR 0.81"
    source:
      file: curriculum_full/gate_log.csv
      format: csv
      row: {stage: "stage1", stage_frames: "150000"}
      column: "success_rate"
      interval: [success_lo, success_hi]
    n: 100
    command: "python train.py +experiment=curriculum_full seed=3"
    section: "#curriculum-full"

  - item: "Table 14, stage 2, whole curriculum in one run (last gate evaluation)"
    paper: 0.98
    paper_text: "SR 0.98"
    source:
      file: curriculum_full/gate_log.csv
      format: csv
      row: {stage: "stage2", stage_frames: "125000"}
      column: "success_rate"
      interval: [success_lo, success_hi]
    n: 100
    command: "python train.py +experiment=curriculum_full seed=3"
    section: "#curriculum-full"

  - item: "Table 14, stage 3, whole curriculum in one run (last gate evaluation)"
    paper: 0.97
    paper_text: "SR 0.97"
    source:
      file: curriculum_full/gate_log.csv
      format: csv
      row: {stage: "stage3", stage_frames: "75000"}
      column: "success_rate"
      interval: [success_lo, success_hi]
    n: 100
    command: "python train.py +experiment=curriculum_full seed=3"
    section: "#curriculum-full"

  - item: "Table 14, stage 4, whole curriculum in one run (last gate evaluation)"
    paper: 0.99
    paper_text: "SR 0.99"
    source:
      file: curriculum_full/gate_log.csv
      format: csv
      row: {stage: "stage4", stage_frames: "75000"}
      column: "success_rate"
      interval: [success_lo, success_hi]
    n: 100
    command: "python train.py +experiment=curriculum_full seed=3"
    section: "#curriculum-full"

  - item: "Table 14, stage 5, whole curriculum in one run (last gate evaluation)"
    paper: 0.96
    paper_text: "SR 0.96"
    source:
      file: curriculum_full/gate_log.csv
      format: csv
      row: {stage: "stage5", stage_frames: "75000"}
      column: "success_rate"
      interval: [success_lo, success_hi]
    n: 100
    command: "python train.py +experiment=curriculum_full seed=3"
    section: "#curriculum-full"

  - item: "Table 14, stage 6, whole curriculum in one run (last gate evaluation)"
    paper: 0.97
    paper_text: "SR 0.97"
    source:
      file: curriculum_full/gate_log.csv
      format: csv
      row: {stage: "stage6", stage_frames: "100000"}
      column: "success_rate"
      interval: [success_lo, success_hi]
    n: 100
    command: "python train.py +experiment=curriculum_full seed=3"
    section: "#curriculum-full"

  - item: "Tables 7 / 16, zero-shot transfer of the stage-5 agent: mean SR over the 11 configurations (seeds 1-3)"
    paper: 0.920
    paper_text: "0.920 (n = 200 each)"
    source:
      file: generalisation/zero_shot.json
      format: json
      key: "summary.mean"
    n: 200
    command: "python -m nrnh_torchrl.spherenav.generalisation zero_shot --agents zoo:curriculum_s1_stage5,zoo:curriculum_s2_stage5,zoo:curriculum_s3_stage5 --out docs/generalisation episodes=200"
    section: "#generalisation"

  - item: "Table 16, ZS-A1 (unseen 15 m arena), start region of the thesis's code (seed 1)"
    paper: 0.52
    paper_text: "0.520 (n = 200)"
    source:
      file: generalisation/zero_shot/curriculum_s1_stage5/results.csv
      format: csv
      row: {id: "ZS-A1"}
      column: "success_rate"
      interval: [success_lo, success_hi]
      n_column: "n"
    command: "python -m nrnh_torchrl.spherenav.generalisation zero_shot --agents zoo:curriculum_s1_stage5 --out docs/generalisation episodes=200"
    section: "#start-region"

  - item: "Table 16, ZS-A1 (unseen 15 m arena), start region of the thesis's code (seed 2)"
    paper: 0.52
    paper_text: "0.520 (n = 200)"
    source:
      file: generalisation/zero_shot/curriculum_s2_stage5/results.csv
      format: csv
      row: {id: "ZS-A1"}
      column: "success_rate"
      interval: [success_lo, success_hi]
      n_column: "n"
    command: "python -m nrnh_torchrl.spherenav.generalisation zero_shot --agents zoo:curriculum_s2_stage5 --out docs/generalisation episodes=200"
    section: "#start-region"

  - item: "Table 16, ZS-A1 (unseen 15 m arena), start region of the thesis's code (seed 3)"
    paper: 0.52
    paper_text: "0.520 (n = 200)"
    source:
      file: generalisation/zero_shot/curriculum_s3_stage5/results.csv
      format: csv
      row: {id: "ZS-A1"}
      column: "success_rate"
      interval: [success_lo, success_hi]
      n_column: "n"
    command: "python -m nrnh_torchrl.spherenav.generalisation zero_shot --agents zoo:curriculum_s3_stage5 --out docs/generalisation episodes=200"
    section: "#start-region"

  - item: "Table 16, ZS-A1, start region of the thesis's text, x, y in [0.6, 1.5] m (seed 1)"
    paper: 0.52
    paper_text: "0.520 (n = 200)"
    source:
      file: generalisation/zs_a1_text_start/results.csv
      format: csv
      row: {id: "ZS-A1"}
      column: "success_rate"
      interval: [success_lo, success_hi]
      n_column: "n"
    command: "python evaluate.py suite=zero_shot checkpoint=zoo:curriculum_s1_stage5 'only=[ZS-A1]' episodes=200 'env_params={start_high: 1.5}'"
    section: "#start-region"

  - item: "Table 16, ZS-A1, start region of the thesis's text, x, y in [0.6, 1.5] m (seed 2)"
    paper: 0.52
    paper_text: "0.520 (n = 200)"
    source:
      file: generalisation/zs_a1_text_start_s2/results.csv
      format: csv
      row: {id: "ZS-A1"}
      column: "success_rate"
      interval: [success_lo, success_hi]
      n_column: "n"
    command: "python evaluate.py suite=zero_shot checkpoint=zoo:curriculum_s2_stage5 'only=[ZS-A1]' episodes=200 'env_params={start_high: 1.5}'"
    section: "#start-region"

  - item: "Table 16, ZS-A1, start region of the thesis's text, x, y in [0.6, 1.5] m (seed 3)"
    paper: 0.52
    paper_text: "0.520 (n = 200)"
    source:
      file: generalisation/zs_a1_text_start_s3/results.csv
      format: csv
      row: {id: "ZS-A1"}
      column: "success_rate"
      interval: [success_lo, success_hi]
      n_column: "n"
    command: "python evaluate.py suite=zero_shot checkpoint=zoo:curriculum_s3_stage5 'only=[ZS-A1]' episodes=200 'env_params={start_high: 1.5}'"
    section: "#start-region"

  - item: "Table 17, warm-up fine-tuning (WU-D/S/H): mean SR after, over the three configurations (seeds 1-3)"
    paper: 0.930
    paper_text: "0.930 (0.975 / 0.950 / 0.865, n = 100)"
    source:
      file: generalisation/warm_up.json
      format: json
      key: "summary.after.mean"
    n: 200
    command: "python -m nrnh_torchrl.spherenav.generalisation warm_up --agents zoo:curriculum_s1_stage5,zoo:curriculum_s2_stage5,zoo:curriculum_s3_stage5 --out docs/generalisation episodes=200"
    section: "#warm-up"

  - item: "Tables 8 / 18, stress sweep: mean SR over the 24 configurations (seeds 1-3)"
    paper: 0.903
    paper_text: "0.903 (§4.7, n = 50 each)"
    source:
      file: generalisation/stress_sweep.json
      format: json
      key: "summary.mean"
    n: 100
    command: "python -m nrnh_torchrl.spherenav.generalisation stress_sweep --agents zoo:curriculum_s1_stage5,zoo:curriculum_s2_stage5,zoo:curriculum_s3_stage5 --out docs/generalisation episodes=100"
    section: "#stress-sweep"
