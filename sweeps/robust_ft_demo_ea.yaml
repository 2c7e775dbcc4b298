# TQC-EA robust seeded by TQC-HP robust's demonstrator (results/ablation/robust_stiff_demo_ea.yaml)
# with more failed-thruster episodes, at the demonstrator's 0.6 and 0.65 ν_max, each evaluated on
# the grid, the goal protocol and every robustness case (results/sweeps/robust-ft-demo-ea.md).
name: robust-ft-demo-ea
base: [results/ablation/robust_stiff_demo_ft_ea.yaml, results/ablation/robust_stiff_demo_ft_065_ea.yaml]
seeds: [1]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
