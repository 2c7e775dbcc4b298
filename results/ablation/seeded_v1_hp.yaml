# Ablation (seeded v1): TQC-HP seeded with the tuned PID's flights (controller_node/demonstrations.py; README, "TQC").
base: learning/config/train_tqc_ea.yaml
name: tqc-hp-seeded-v1
checkpoint_every: 40000
top_quantiles_to_drop_per_net: 2
demonstrations: {bc_weight: 5.0, bc_weight_until_env_steps: 400000, demonstrator_twist_limit_scale: null}
env: {reward: tqc-hp}
n_steps: null
