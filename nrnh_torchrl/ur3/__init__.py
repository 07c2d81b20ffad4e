"""UR3 goal reaching: B-spline path smoothing and the Table 3 experiment (the tabular learners are in the core)."""
