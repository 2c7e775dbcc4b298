# Ablation v2 (TQC-HP from scratch, previously shipped; the Fig. 2 TQC run): the paper's reward (Table I), our fast-CPU settings (README, "Ablation").
base: learning/config/train_tqc_ea.yaml
name: tqc-hp-v2
total_env_steps: 400000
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
