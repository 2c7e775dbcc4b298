# TQC-EA trained for model mismatch (learning/config/train_tqc_ea_robust.yaml) over seeds,
# evaluated on the grid, the goal protocol and every robustness case.
name: robust-tqc-ea
base: learning/config/train_tqc_ea_robust.yaml
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
