# Ablation (seeded A, TQC-EA reward) — controller_node/demonstrations.py; README, "Ablation".
base: learning/config/train_tqc_ea.yaml
name: ea-seeded-A
n_steps: null
demonstrations: {demonstrator_twist_limit_scale: null}
