# Ablation (DAgger 16 + hinge, lr ramp over 520 k): results/ablation/seeded_stiff_d16_sat_hp.yaml with the
# learning-rate ramp (3e-4 → 1e-4) ending with the hour instead of at 1 M, to steady the late hold.
base: learning/config/train_tqc_hp.yaml
name: hp-seeded-stiff-d16-sat-lr520k
total_env_steps: 520000
net_arch: [256, 256]
demonstrations: {dagger_iterations: 16}
