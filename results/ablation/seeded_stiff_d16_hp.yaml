# Ablation (DAgger 16, no hinge): the shipped TQC-HP recipe (train_tqc_hp.yaml, = the bc 3 M
# row) with 16 DAgger iterations instead of 8, its only change (its clone alone:
# results/ablation/clone_d16_hp.yaml). Does the DAgger 16 + hinge row's late hold come from the hinge?
base: learning/config/train_tqc_hp.yaml
name: hp-seeded-stiff-d16
net_arch: [256, 256]
demonstrations: {dagger_iterations: 16, bc_saturation_weight: null}
