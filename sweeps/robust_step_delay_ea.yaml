# The robust TQC-EA recipe with a delay drawn anew every step and fewer failed thrusters
# (results/ablation/robust_step_delay_ea.yaml), evaluated on the grid, the goal protocol and
# every robustness case (results/sweeps/robust-step-delay-ea.md).
name: robust-step-delay-ea
base: results/ablation/robust_step_delay_ea.yaml
seeds: [1]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
