# Ablation: TQC-EA stage 2 of 2, stage 1 trained on for 45 min more from its final networks (previously shipped; README, "Ablation").
base: learning/config/train_tqc_ea.yaml
name: tqc-ea-cover-ft
total_env_steps: 480000
max_wall_time_s: 2700
init_from: runs/tqc-ea-cover/final_model.zip
learning_rate: 0.0005
learning_starts: 5000
checkpoint_every: 40000
top_quantiles_to_drop_per_net: 2
env: {start_distribution: cover}
learning_rate_final: null
n_steps: null
ent_coef: null
demonstrations: null
