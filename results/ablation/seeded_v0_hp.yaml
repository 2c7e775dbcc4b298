# Ablation (seeded v0: the actor collapsed): TQC-HP seeded with the tuned PID's flights (controller_node/demonstrations.py; README, "TQC").
base: learning/config/train_tqc_ea.yaml
name: tqc-hp-seeded-v0
checkpoint_every: 40000
top_quantiles_to_drop_per_net: 2
demonstrations: {actor_frozen_env_steps: 20000, bc_weight: 2.0, bc_weight_until_env_steps: 150000,
  actor_learning_rate_scale: null, demonstrator_twist_limit_scale: null}
env: {reward: tqc-hp}
n_steps: null
