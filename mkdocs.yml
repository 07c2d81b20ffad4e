site_name: nrnh-torchrl
site_description: TorchRL + Hydra + PyBullet re-implementations of NRNH-AR, the SphereNav thesis and UR3 goal reaching
docs_dir: docs
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy

markdown_extensions:
  - tables
  - admonition
  - attr_list
  - toc:
      permalink: true
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
  - pymdownx.superfences
  - pymdownx.details

# The run artefacts under docs/<study>/ (md, csv, json) are kept as data files and linked from the results
# pages; they are not pages of their own in the navigation.
not_in_nav: |
  /*/**/*.md
  /nrnh_table6.md
  /nrnh_table6_maze.md
  /ur3_table3.md
  /compute_efficiency_*.md
  /performance_runs/*.md
  /robustness/**/*.md
  /generalisation/**/*.md

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Shipped agents: zoo.md
  - Configuration: configuration.md
  - Design: design.md
  - Results:
      - NRNH-AR (car robot): results/nrnh-ar.md
      - SphereNav thesis (sphere robot): results/spherenav.md
      - UR3 goal reaching: results/ur3.md
  - Performance: performance.md
  - Deployment: deployment.md
  - Robustness: robustness.md
  - Reliability: reliability.md
  - Sweeps on a cluster: cluster.md
  - Development: development.md
