# TQC-HP as a residual on its demonstrator PID (the shipped tqc-hp-robust, learning/config/train_tqc_hp_robust.yaml)
# over seeds 1-3, two runs side by side, each evaluated on the grid, the goal protocol and
# every robustness case (results/sweeps/residual-tqc-hp.md).
name: residual-tqc-hp
base: learning/config/train_tqc_hp_robust.yaml
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
