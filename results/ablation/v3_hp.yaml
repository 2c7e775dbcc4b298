# Ablation: TQC-HP v3 = v2 + linear learning-rate ramp + observation normalisation (README, "Ablation").
base: learning/config/train_tqc_ea.yaml
name: tqc-hp-v3
total_env_steps: 450000
max_wall_time_s: 3540
learning_rate: 0.0005
learning_rate_final: 5.0e-05
normalize_observations: true
learning_starts: 5000
checkpoint_every: 40000
top_quantiles_to_drop_per_net: 2
env: {reward: tqc-hp}
n_steps: null
ent_coef: null
demonstrations: null
