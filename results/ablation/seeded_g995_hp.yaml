# Ablation (seeded g995): the shipped TQC-HP recipe with γ 0.995 instead of 0.98 (a 10 s horizon,
# twice the grid's transients) — controller_node/demonstrations.py; README, "Ablation".
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-g995
gamma: 0.995
env: {reward: tqc-hp}
demonstrations: {demonstrator_twist_limit_scale: null}
