# TQC-EA robust with a thruster failed in half the episodes, seeded by TQC-HP robust's
# demonstrator at 0.65 ν_max (results/ablation/robust_stiff_demo_ft_065_ea.yaml), over seeds,
# each evaluated on the grid, the goal protocol and every robustness case
# (results/sweeps/robust-ft-065-ea-seeds.md). The shipped table's seed 1 is sweeps/robust_ft_demo_ea.yaml's
# trial of the same recipe and seed, copied into this sweep's folder.
name: robust-ft-065-ea-seeds
base: [results/ablation/robust_stiff_demo_ft_065_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
