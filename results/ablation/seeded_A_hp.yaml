# Ablation (seeded A): bc_weight 20 until 1 M, 5 quantiles dropped per net — controller_node/demonstrations.py; README, "Ablation".
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-A
env: {reward: tqc-hp}
n_steps: null
demonstrations: {demonstrator_twist_limit_scale: null}
