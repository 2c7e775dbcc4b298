# Ablation (seeded A + 8-step TD, TQC-EA reward, tuned-PID demonstrator) — controller_node/demonstrations.py; README, "Ablation".
base: learning/config/train_tqc_ea.yaml
name: ea-seeded-n8
demonstrations: {demonstrator_twist_limit_scale: null}
