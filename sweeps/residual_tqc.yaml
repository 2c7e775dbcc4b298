# TQC-HP and TQC-EA as residuals on a PID (learning/config/train_tqc_{hp,ea}_residual.yaml)
# over seeds, two runs side by side, each evaluated on the grid, the goal protocol and every
# robustness case (results/sweeps/residual-tqc.md).
name: residual-tqc
base: [learning/config/train_tqc_hp_residual.yaml, learning/config/train_tqc_ea_residual.yaml]
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
