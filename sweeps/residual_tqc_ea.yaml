# TQC-EA as a residual on a PID at 0.7 ν_max (the shipped tqc-ea-robust,
# learning/config/train_tqc_ea_robust.yaml)
# over seeds 1-3, two runs side by side, each evaluated on the grid, the goal protocol and
# every robustness case (results/sweeps/residual-tqc-ea.md).
name: residual-tqc-ea
base: learning/config/train_tqc_ea_robust.yaml
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
