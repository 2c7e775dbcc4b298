# The learned twist limit on the graded base (learning/config/pid_demo_soft_graded.yaml at
# ν_max × 0.75, min-power) on surge and sway alone, at two energy weights, over seeds 1-9,
# six runs side by side for 40 min at a time, each evaluated on the grid.
name: residual-soft-graded-xy-ea
base: [results/ablation/residual_soft_graded_twist_limit_xy_energy_ea.yaml, results/ablation/residual_soft_graded_twist_limit_xy_mid_ea.yaml]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9]
protocols: [grid]
cpus_per_trial: 0.33
