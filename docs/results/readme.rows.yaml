# Summary rows of the README's results table (the generator rebuilds the table between the
# "BEGIN GENERATED: summary" / "END GENERATED: summary" markers of README.md from this file).
# One row per reproduced paper table, copied from the pages' rows files (nrnh-ar / spherenav / ur3 .rows.yaml);
# source.file stays relative to docs/, section is a link relative to the README.
rows:
- item: 'NRNH-AR Table 2: CNN2 held-out accuracy'
  paper: null
  paper_text: not reported (Table 2 gives the architecture)
  source:
    file: car_confusion_cnn2.json
    format: json
    key: accuracy
  n: 400
  command: python train.py phase=perception env=car_static_a
  section: docs/results/nrnh-ar.md#perception
- item: 'NRNH-AR Table 6: NRNH-AR, DRL episodes that found the target (%)'
  paper: 97.62
  paper_text: 97.62 %
  source:
    file: nrnh_table6.md
    format: md_table
    table: 0
    row:
      method: NRNH-AR
    column: DRL episodes successful (paper's measure)
  n: 630
  command: python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception
  section: docs/results/nrnh-ar.md#table-6
- item: 'NRNH-AR Table 4: DRL learning oscillation sigma(A)'
  paper: 0.0034
  source:
    file: nrnh_table6.md
    format: md_table
    table: 1
    row:
      phase: drl
    column: learning oscillation sigma(A)
  n: 3
  command: python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception
  section: docs/results/nrnh-ar.md#table-4
- item: 'SphereNav Table 9: baseline DDPG with the published bug, SR'
  paper: 0.0
  paper_text: SR 0.0 %, CR 100 %, 50 steps, return −121.26
  source: null
  note: no kept artefact; rerun python train.py +experiment=table9_legacy
  n: 100
  command: python train.py +experiment=table9_legacy
  section: docs/results/spherenav.md#table-9
- item: 'SphereNav Table 10: final-reward SAC, obstacle-free arena, 20k frames, SR (seeds 1-3)'
  paper: 1.0
  paper_text: SR 100 %
  source:
    file: table10/table10.md
    format: md_table
    table: 0
    row: {Algorithm: SAC}
    column: SR pooled [95 % Wilson]
  command: python -m nrnh_torchrl.spherenav.table10 outputs/table10 --workers 1
  section: docs/results/spherenav.md#obstacle-free-arena
- item: 'SphereNav Table 11: SAC, controlled static scene, SR (seeds 1, 2)'
  paper: 1.0
  paper_text: 100 %
  source:
    file: algo_selection_300k/algo_selection.md
    format: md_table
    table: 0
    row:
      Metric: Success, all seeds pooled [95 % Wilson]
    column: SAC (ours)
  n: 200
  command: python train.py -m +experiment=algo_selection algo=sac env=spherenav_controlled_static seed=1,2
  section: docs/results/spherenav.md#algo-static
- item: 'SphereNav Table 12: SAC, controlled dynamic scene, SR (seeds 1, 2)'
  paper: 1.0
  paper_text: 100 %
  source:
    file: algo_selection_300k_dynamic/algo_selection.md
    format: md_table
    table: 0
    row:
      Metric: Success, all seeds pooled [95 % Wilson]
    column: SAC (ours)
  n: 200
  command: python train.py -m +experiment=algo_selection algo=sac env=spherenav_controlled_dynamic seed=1,2
  section: docs/results/spherenav.md#algo-dynamic
- item: 'SphereNav Table 13: SAC (static-trained), mean SR over UA–UD'
  paper: 0.6825
  paper_text: '0.6825'
  source:
    file: algo_selection_300k/algo_selection.md
    format: md_table
    table: 1
    row:
      Scene: '**mean**'
    column: SAC SR
  n: 800
  command: python -m nrnh_torchrl.spherenav.algo_selection outputs/multirun/<date>/<time>
  section: docs/results/spherenav.md#algo-static
- item: 'SphereNav Table 16: zero-shot mean SR over the 11 configurations (seeds 1-3)'
  paper: 0.920
  paper_text: zero-shot mean SR 0.920
  source:
    file: generalisation/zero_shot.json
    format: json
    key: summary.mean
  n: 200
  command: python -m nrnh_torchrl.spherenav.generalisation zero_shot --agents zoo:curriculum_s1_stage5,zoo:curriculum_s2_stage5,zoo:curriculum_s3_stage5 --out docs/generalisation episodes=200
  section: docs/results/spherenav.md#generalisation
- item: 'SphereNav Table 14: stage 1, `+experiment=stage1_best`, 4 seeds fresh'
  paper: 0.81
  paper_text: SR 0.81
  source:
    file: stage1_retest/lidar_rate_nstep3_still_align_warm20k_20hz_safe_path.csv
    format: csv
    row: {final: "True"}
    pool: {rate: success_rate, n: n}
  command: 'python train.py +experiment=stage1_best seed=1  # and 2, 6, 7; then python -m nrnh_torchrl.studies.retest <folder>'
  section: docs/results/spherenav.md#stage1-best
- item: 'SphereNav Table 14: stage 2, gated curriculum'
  paper: 0.98
  paper_text: SR 0.98
  source:
    file: curriculum_stages12/curriculum.md
    format: md_table
    table: 0
    row:
      stage: stage2
    column: SR [95% CI]
  n: 100
  command: python train.py +experiment=curriculum_stages12 seed=3
  section: docs/results/spherenav.md#curriculum-stages-1-2
- item: 'SphereNav Table 14: stage 6, whole curriculum in one run'
  paper: 0.97
  paper_text: SR 0.97
  source:
    file: curriculum_full/gate_log.csv
    format: csv
    row:
      stage: stage6
      stage_frames: '100000'
    column: success_rate
    interval: [success_lo, success_hi]
  n: 100
  command: python train.py +experiment=curriculum_full seed=3
  section: docs/results/spherenav.md#curriculum-full
- item: 'UR3 Table 3: Q-learning accuracy error δ_d (%)'
  paper: 2.98
  paper_text: 2.98 %
  source:
    file: ur3_table3.md
    format: md_table
    table: 0
    row:
      Learning technique: Q-Learning (ours, n=3)
    column: Accuracy error δ_d
  n: 3
  command: python train.py +experiment=ur3_table3
  section: docs/results/ur3.md#table-3
