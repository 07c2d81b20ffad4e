"""The UR3 goal-reaching world: the reach env, its kinematics, workspace boxes and reward."""
