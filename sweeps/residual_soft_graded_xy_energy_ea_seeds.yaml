# The surge-and-sway twist limit on the graded base at α6 -2.6
# (results/ablation/residual_soft_graded_twist_limit_xy_energy_ea.yaml) on twelve fresh seeds,
# 10-21: a replication of sweeps/residual_soft_graded_xy_ea.yaml's seeds 1-9, six runs side
# by side for 40 min at a time, each evaluated on the grid.
name: residual-soft-graded-xy-energy-ea-seeds
base: results/ablation/residual_soft_graded_twist_limit_xy_energy_ea.yaml
seeds: [10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21]
protocols: [grid]
cpus_per_trial: 0.33
