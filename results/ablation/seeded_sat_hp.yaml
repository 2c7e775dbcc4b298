# Ablation (seeded sat): the shipped TQC-HP recipe with the saturation hinge in behaviour cloning
# and in the BC term (controller_node/demonstrations.py; README, "Ablation").
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-sat
demonstrations: {bc_saturation_weight: 0.2, demonstrator_twist_limit_scale: null}
env: {reward: tqc-hp}
