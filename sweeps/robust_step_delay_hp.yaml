# The robust TQC-HP recipe with a delay drawn anew every step (results/ablation/
# robust_step_delay_hp.yaml), evaluated on the grid, the goal protocol and every robustness
# case (results/sweeps/robust-step-delay-hp.md).
name: robust-step-delay-hp
base: results/ablation/robust_step_delay_hp.yaml
seeds: [1]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
