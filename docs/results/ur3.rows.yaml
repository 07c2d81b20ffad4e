# Summary rows of docs/results/ur3.md (the generator rebuilds the table between the
# "BEGIN GENERATED: summary" / "END GENERATED: summary" markers from this file).
# paper: from the paper text seeds/ur3-rl-drl-goal-reaching-paper.txt, Table 3. source.file: relative to docs/.
# Our cells are mean ± sample std over seeds 1-3 (no confidence interval, so the verdict is '—').
rows:
  - item: "Table 3, Q-Learning: best solution, episode"
    paper: 279
    paper_text: "episode 279"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Q-Learning (ours, n=3)"}
      column: "Best solution (episode; time)"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, Q-Learning: points P_i → P_t"
    paper: 63
    paper_text: "63"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Q-Learning (ours, n=3)"}
      column: "Points P_i → P_t"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, Q-Learning: accuracy error δ_d (%)"
    paper: 2.98
    paper_text: "2.98 %"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Q-Learning (ours, n=3)"}
      column: "Accuracy error δ_d"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, Q-Learning: time with B-spline (s)"
    paper: 2.27
    paper_text: "2.27 s"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Q-Learning (ours, n=3)"}
      column: "Time B-spline"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, SARSA: best solution, episode"
    paper: 772
    paper_text: "episode 772"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "SARSA (ours, n=3)"}
      column: "Best solution (episode; time)"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, SARSA: points P_i → P_t"
    paper: 92
    paper_text: "92"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "SARSA (ours, n=3)"}
      column: "Points P_i → P_t"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, SARSA: accuracy error δ_d (%)"
    paper: 8.48
    paper_text: "8.48 %"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "SARSA (ours, n=3)"}
      column: "Accuracy error δ_d"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, SARSA: time with B-spline (s)"
    paper: 4.33
    paper_text: "4.33 s"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "SARSA (ours, n=3)"}
      column: "Time B-spline"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, DQN: best solution, episode"
    paper: 440
    paper_text: "episode 440"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Deep Q-Network (ours, n=3)"}
      column: "Best solution (episode; time)"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, DQN: points P_i → P_t"
    paper: 83
    paper_text: "83"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Deep Q-Network (ours, n=3)"}
      column: "Points P_i → P_t"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, DQN: accuracy error δ_d (%)"
    paper: 4.16
    paper_text: "4.16 %"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Deep Q-Network (ours, n=3)"}
      column: "Accuracy error δ_d"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, DQN: time with B-spline (s)"
    paper: 2.89
    paper_text: "2.89 s"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Deep Q-Network (ours, n=3)"}
      column: "Time B-spline"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, Deep SARSA: best solution, episode"
    paper: 371
    paper_text: "episode 371"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Deep SARSA (ours, n=3)"}
      column: "Best solution (episode; time)"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, Deep SARSA: points P_i → P_t"
    paper: 78
    paper_text: "78"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Deep SARSA (ours, n=3)"}
      column: "Points P_i → P_t"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, Deep SARSA: accuracy error δ_d (%)"
    paper: 2.9
    paper_text: "2.90 %"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Deep SARSA (ours, n=3)"}
      column: "Accuracy error δ_d"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3, Deep SARSA: time with B-spline (s)"
    paper: 2.44
    paper_text: "2.44 s"
    source:
      file: ur3_table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Deep SARSA (ours, n=3)"}
      column: "Time B-spline"
    n: 3
    command: "python train.py +experiment=ur3_table3"
    section: "#table-3"

  - item: "Table 3 over 20 random targets, Q-Learning: accuracy error δ_d (%), mean ± sd"
    paper: 2.98
    paper_text: "2.98 % (one target)"
    source:
      file: ur3_targets/table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "Q-Learning (ours, n=20)"}
      column: "Accuracy error δ_d"
    n: 20
    command: "python train.py +experiment=ur3_table3 'ur3_table3.methods=[q_learning,sarsa]' 'ur3_table3.seeds=[1]' 'ur3_table3.target_seeds=[0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19]'"
    section: "#random-targets"

  - item: "Table 3 over 20 random targets, SARSA: accuracy error δ_d (%), mean ± sd"
    paper: 8.48
    paper_text: "8.48 % (one target)"
    source:
      file: ur3_targets/table3.md
      format: md_table
      table: 0
      row: {"Learning technique": "SARSA (ours, n=20)"}
      column: "Accuracy error δ_d"
    n: 20
    command: "python train.py +experiment=ur3_table3 'ur3_table3.methods=[q_learning,sarsa]' 'ur3_table3.seeds=[1]' 'ur3_table3.target_seeds=[0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19]'"
    section: "#random-targets"
