# Ablation (seeded e16): the shipped TQC-HP recipe with the entropy target -16 instead of SB3's -8
# (controller_node/demonstrations.py; README, "Ablation").
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-e16
target_entropy: -16.0
env: {reward: tqc-hp}
demonstrations: {demonstrator_twist_limit_scale: null}
