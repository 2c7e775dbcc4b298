# TQC-EA robust with a thruster failed in half the episodes, seeded by TQC-HP robust's
# demonstrator at 0.63 ν_max (results/ablation/robust_stiff_demo_ft_063_ea.yaml), over seeds,
# each evaluated on the grid, the goal protocol and every robustness case
# (results/sweeps/robust-ft-063-ea-seeds.md).
name: robust-ft-063-ea-seeds
base: [results/ablation/robust_stiff_demo_ft_063_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
