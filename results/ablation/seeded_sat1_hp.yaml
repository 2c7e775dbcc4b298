# Ablation (seeded sat1): the shipped TQC-HP recipe with the saturation hinge at weight 1 in behaviour
# cloning and in the BC term (controller_node/demonstrations.py; README, "Ablation").
base: learning/config/train_tqc_ea.yaml
name: hp-seeded-sat1
demonstrations: {bc_saturation_weight: 1.0, demonstrator_twist_limit_scale: null}
env: {reward: tqc-hp}
