# Thesis §3.5.2, Table 17: warm-up fine-tuning on three hard zero-shot configurations. Each is evaluated
# zero-shot (the same seeds as its zero-shot configuration), fine-tuned for `gradient_steps` gradient updates
# in that configuration, and evaluated again on fresh seeds; the report gives ΔSR and ΔCR.
defaults:
  - zero_shot@source

name: warm_up
kind: warm_up
episodes: 100
seed_slot: 0
# warm-up id -> the zero-shot configuration it fine-tunes on (WU-D = ZS-D2, WU-S = ZS-S2, WU-H = ZS-H1)
configurations:
  WU-D: {from: ZS-D2}
  WU-S: {from: ZS-S2}
  WU-H: {from: ZS-H1}
gradient_steps: 10000
# empty: updates begin on the transitions the fine-tuning collects (as the published code did);
# filled: first collect `fill_frames` transitions with the loaded policy's exploration, then update
replay_start: empty
fill_frames: 5000
# gradient updates per collected frame; null = the checkpoint's train.utd_ratio
utd_ratio: null
frames_per_batch: 50
# keep updating the observation statistics while fine-tuning (as training does)
update_obs_norm: true
# fine-tune with algo.fast_losses (the same losses and gradients, tested against torchrl's; the faster learner of
# the README's Performance section);
# null = as the checkpoint was trained
fast_losses: true

# Table 17
thesis:
  source: Table 17
  n: 100
  results:
    WU-D: {before: {success_rate: 0.975, collision_rate: 0.025, mean_return: 886.5},
           after: {success_rate: 0.975, collision_rate: 0.025, mean_return: 890.7}}
    WU-S: {before: {success_rate: 0.990, collision_rate: 0.010, mean_return: 899.1},
           after: {success_rate: 0.950, collision_rate: 0.050, mean_return: 859.3}}
    WU-H: {before: {success_rate: 0.975, collision_rate: 0.025, mean_return: 885.2},
           after: {success_rate: 0.865, collision_rate: 0.135, mean_return: 795.9}}
