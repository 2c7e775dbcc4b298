# Ablation (seeded B): actor frozen 80 k, actor lr x 0.03, 5 quantiles dropped per net — controller_node/demonstrations.py; README, "Ablation".
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-B
demonstrations: {actor_frozen_env_steps: 80000, actor_learning_rate_scale: 0.03, bc_weight: 5.0,
  bc_weight_until_env_steps: 400000, demonstrator_twist_limit_scale: null}
env: {reward: tqc-hp}
n_steps: null
