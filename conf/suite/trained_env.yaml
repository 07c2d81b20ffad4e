# The checkpoint's own training env: behavioural failure analysis where the agent was trained (thesis §4.1),
# e.g. the baseline DDPG of Table 9 as published and without the ground-contact bug:
#   python evaluate.py suite=trained_env checkpoint=<run of +experiment=table9_legacy>
#   python evaluate.py suite=trained_env checkpoint=<run of +experiment=table9_fixed>
# Add variants with env_params=... or more configurations.
name: trained_env
kind: evaluate
base: checkpoint
episodes: 100
seed_slot: 2
configurations:
  TRAINED: {axis: Trained env, description: the env of the checkpoint's training config, params: {}}
