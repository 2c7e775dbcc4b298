# Ablation (seeded stiff, bc 3 M, DAgger 16, hinge 1, Q filter): the DAgger-16 + hinge row
# with the pull kept only where the critics prefer the demonstrated action (bc_q_filter).
base: learning/config/train_tqc_hp.yaml
name: hp-seeded-stiff-d16-sat-qf
net_arch: [256, 256]
demonstrations: {dagger_iterations: 16, bc_q_filter: true}
