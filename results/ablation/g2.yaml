# Ablation: TQC-HP (v2) with gradient_steps 2 instead of 4, 200 k env steps (README, "Ablation").
base: learning/config/train_tqc_ea.yaml
name: ablation-tqc-hp-g2
total_env_steps: 200000
gradient_steps: 2
learning_rate: 0.0005
learning_starts: 5000
checkpoint_every: 50000
top_quantiles_to_drop_per_net: 2
env: {reward: tqc-hp}
max_wall_time_s: null
learning_rate_final: null
n_steps: null
ent_coef: null
demonstrations: null
