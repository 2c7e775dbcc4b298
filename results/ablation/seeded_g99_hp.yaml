# Ablation (seeded g99): the shipped TQC-HP recipe with γ 0.99 instead of 0.98 (a 5 s horizon,
# the length of the grid's transients) — controller_node/demonstrations.py; README, "Ablation".
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-g99
gamma: 0.99
env: {reward: tqc-hp}
demonstrations: {demonstrator_twist_limit_scale: null}
