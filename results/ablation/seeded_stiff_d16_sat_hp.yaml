# Ablation (seeded stiff, bc 3 M, DAgger 16, hinge 1): the bc 3 M row with 16 DAgger
# iterations instead of 8 and the saturation hinge at 1 (two better clones: README, "Ablation").
base: learning/config/train_tqc_hp.yaml
name: hp-seeded-stiff-d16-sat
net_arch: [256, 256]
demonstrations: {dagger_iterations: 16}
