# Summary rows of docs/results/nrnh-ar.md (the generator rebuilds the table between the
# "BEGIN GENERATED: summary" / "END GENERATED: summary" markers from this file).
# paper: from the paper text seeds/nrnh-ar-trifold-learning-paper.txt (Table 6: accuracy in %; Table 4: buffer, sigma(A)).
# source.file: relative to docs/.
rows:
  - item: "Table 2, CNN2 (eta = 623 images, 50 epochs): held-out accuracy"
    paper: null
    paper_text: "not reported (Table 2 gives the architecture)"
    source:
      file: car_confusion_cnn2.json
      format: json
      key: "accuracy"
    n: 400
    command: "python train.py phase=perception env=car_static_a"
    section: "#perception"

  - item: "Table 6, DQN: DRL training episodes that found the target (%)"
    paper: 81.9
    paper_text: "81.90 %"
    source:
      file: nrnh_table6.md
      format: md_table
      table: 0
      row: {method: "DQN"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-6"

  - item: "Table 6, DDPG: DRL training episodes that found the target (%)"
    paper: 56.19
    paper_text: "56.19 %"
    source:
      file: nrnh_table6.md
      format: md_table
      table: 0
      row: {method: "DDPG"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-6"

  - item: "Table 6, TD3: DRL training episodes that found the target (%)"
    paper: 68.57
    paper_text: "68.57 %"
    source:
      file: nrnh_table6.md
      format: md_table
      table: 0
      row: {method: "TD3"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-6"

  - item: "Table 6, NRNH-AR: DRL training episodes that found the target (%)"
    paper: 97.62
    paper_text: "97.62 %"
    source:
      file: nrnh_table6.md
      format: md_table
      table: 0
      row: {method: "NRNH-AR"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-6"

  - item: "Table 6, DDPG-m: DRL training episodes that found the target (%)"
    paper: 86.19
    paper_text: "86.19 %"
    source:
      file: nrnh_table6.md
      format: md_table
      table: 0
      row: {method: "DDPG-m"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-6"

  - item: "Table 6, TD3-m: DRL training episodes that found the target (%)"
    paper: 96.19
    paper_text: "96.19 %"
    source:
      file: nrnh_table6.md
      format: md_table
      table: 0
      row: {method: "TD3-m"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-6"

  - item: "Table 6, NRNH-AR (dynamic): DRL training episodes that found the target (%)"
    paper: 86.0
    paper_text: "86.00 %"
    source:
      file: nrnh_table6.md
      format: md_table
      table: 0
      row: {method: "NRNH-AR (dynamic)"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-6"

  - item: "Table 4, SSL: experience buffer at convergence"
    paper: 50
    source:
      file: nrnh_table6.md
      format: md_table
      table: 1
      row: {phase: "ssl"}
      column: "experience buffer at convergence"
    n: 3
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-4"

  - item: "Table 4, SSL: learning oscillation sigma(A)"
    paper: 0.4127
    source:
      file: nrnh_table6.md
      format: md_table
      table: 1
      row: {phase: "ssl"}
      column: "learning oscillation sigma(A)"
    n: 3
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-4"

  - item: "Table 4, USL: experience buffer at convergence"
    paper: 640
    source:
      file: nrnh_table6.md
      format: md_table
      table: 1
      row: {phase: "usl"}
      column: "experience buffer at convergence"
    n: 3
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-4"

  - item: "Table 4, USL: learning oscillation sigma(A)"
    paper: 0.0939
    source:
      file: nrnh_table6.md
      format: md_table
      table: 1
      row: {phase: "usl"}
      column: "learning oscillation sigma(A)"
    n: 3
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-4"

  - item: "Table 4, DRL: experience buffer at convergence"
    paper: 850
    source:
      file: nrnh_table6.md
      format: md_table
      table: 1
      row: {phase: "drl"}
      column: "experience buffer at convergence"
    n: 3
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-4"

  - item: "Table 4, DRL: learning oscillation sigma(A)"
    paper: 0.0034
    source:
      file: nrnh_table6.md
      format: md_table
      table: 1
      row: {phase: "drl"}
      column: "learning oscillation sigma(A)"
    n: 3
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-4"

  - item: "Table 4, DRL: reaction delay (CNN2 + actor), ms"
    paper: 100
    paper_text: "0.1 s (Jetson Nano)"
    source:
      file: nrnh_table6.md
      format: md_table
      table: 1
      row: {phase: "drl"}
      column: "reaction delay ms"
    n: 3
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-4"

  - item: "Figs. 11-12, episode-reward curves of the baselines and the -m variants"
    paper: null
    paper_text: "figures"
    source: null
    note: "figures only (docs/figures/nrnh_fig11.png, nrnh_fig12.png); rerun python train.py +experiment=nrnh_table6"
    command: "python train.py +experiment=nrnh_table6 nrnh_table6.models_dir=<perception run>/perception"
    section: "#table-4"

  - item: "Phase order (not in the paper): SSL -> USL -> DRL, DRL training episodes that found the target (%)"
    paper: 97.62
    paper_text: "97.62 % (NRNH-AR, Table 6)"
    source:
      file: nrnh_phase_order/report.md
      format: md_table
      table: 0
      row: {method: "NRNH-AR"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_phase_order nrnh_table6.models_dir=zoo/car_trifold_s1"
    section: "#phase-order"

  - item: "Phase order (not in the paper): SSL -> DRL, without USL (%)"
    paper: null
    paper_text: "not run in the paper"
    source:
      file: nrnh_phase_order/report.md
      format: md_table
      table: 0
      row: {method: "SSL-DRL"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_phase_order nrnh_table6.models_dir=zoo/car_trifold_s1"
    section: "#phase-order"

  - item: "Phase order (not in the paper): USL -> DRL, without SSL (%)"
    paper: null
    paper_text: "not run in the paper"
    source:
      file: nrnh_phase_order/report.md
      format: md_table
      table: 0
      row: {method: "USL-DRL"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_phase_order nrnh_table6.models_dir=zoo/car_trifold_s1"
    section: "#phase-order"

  - item: "Phase order (not in the paper): the tri-fold learner's DRL phase alone (%)"
    paper: null
    paper_text: "not run in the paper"
    source:
      file: nrnh_phase_order/report.md
      format: md_table
      table: 0
      row: {method: "DRL"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_phase_order nrnh_table6.models_dir=zoo/car_trifold_s1"
    section: "#phase-order"

  - item: "Arena (b), NRNH-AR-a (tri-fold in (a), DRL in (b)): DRL training episodes that found the target (%)"
    paper: null
    paper_text: "trained in (b), no number given"
    source:
      file: nrnh_arenas/table6.md
      format: md_table
      table: 1
      row: {method: "NRNH-AR-a"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_arenas nrnh_table6.models_dir=zoo/car_trifold_s1"
    section: "#arenas"

  - item: "Arena (c), NRNH-AR-a: DRL training episodes that found the target (%)"
    paper: null
    paper_text: "trained in (c); Fig. 8 shows one path"
    source:
      file: nrnh_arenas/table6.md
      format: md_table
      table: 2
      row: {method: "NRNH-AR-a"}
      column: "DRL episodes successful (paper's measure)"
    n: 630
    command: "python train.py +experiment=nrnh_arenas nrnh_table6.models_dir=zoo/car_trifold_s1"
    section: "#arenas"

  - item: "Pocket arena (ours), NRNH-AR-a: final evaluation success (%)"
    paper: null
    paper_text: "not in the paper"
    source:
      file: nrnh_arenas/table6.md
      format: md_table
      table: 3
      row: {method: "NRNH-AR-a"}
      column: "final eval success"
    n: 150
    command: "python train.py +experiment=nrnh_arenas nrnh_table6.models_dir=zoo/car_trifold_s1"
    section: "#arenas"

  - item: "Pocket arena (ours), NRNH-AR trained there (SSL -> USL -> DRL): final evaluation success (%)"
    paper: null
    paper_text: "not in the paper"
    source:
      file: nrnh_arenas/table6.md
      format: md_table
      table: 3
      row: {method: "NRNH-AR"}
      column: "final eval success"
    n: 150
    command: "python train.py +experiment=nrnh_arenas nrnh_table6.models_dir=zoo/car_trifold_s1"
    section: "#arenas"

  - item: "Pocket arena (ours), DDPG from scratch, the best baseline there: final evaluation success (%)"
    paper: null
    paper_text: "not in the paper"
    source:
      file: nrnh_arenas/table6.md
      format: md_table
      table: 3
      row: {method: "DDPG"}
      column: "final eval success"
    n: 150
    command: "python train.py +experiment=nrnh_arenas nrnh_table6.models_dir=zoo/car_trifold_s1"
    section: "#arenas"
