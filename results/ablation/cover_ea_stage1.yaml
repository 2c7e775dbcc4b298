# Ablation: TQC-EA stage 1 of 2 (v2 settings on "cover" starts, 1-hour budget; README, "Ablation").
base: learning/config/train_tqc_ea.yaml
name: tqc-ea-cover
total_env_steps: 480000
max_wall_time_s: 3540
learning_rate: 0.0005
learning_starts: 5000
checkpoint_every: 40000
top_quantiles_to_drop_per_net: 2
env: {start_distribution: cover}
learning_rate_final: null
n_steps: null
ent_coef: null
demonstrations: null
