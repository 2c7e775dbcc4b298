# The same recipe at the heavier energy weight α6 -2.9
# (results/ablation/residual_soft_graded_twist_limit_xy_mid_ea.yaml) on six fresh seeds,
# 10-15: does the front claim of α6 -2.6 (sweeps/residual_soft_graded_xy_energy_ea_seeds.yaml)
# hold at another weight? Six runs side by side for 40 min, each evaluated on the grid.
name: residual-soft-graded-xy-mid-ea-seeds
base: results/ablation/residual_soft_graded_twist_limit_xy_mid_ea.yaml
seeds: [10, 11, 12, 13, 14, 15]
protocols: [grid]
cpus_per_trial: 0.33
