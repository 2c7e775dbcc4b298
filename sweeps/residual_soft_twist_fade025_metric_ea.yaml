# The faded surge-and-sway twist residual on eq. 5 in Table II's units, x weighted 2×, on
# the soft-approach PID at ν_max × 0.8, faded within 0.25 m of the goal (the settling
# band) instead of 0.5 m, with y weighted 1.5× and 2×, over seeds 1-3, six runs side by
# side, each evaluated on the grid: beyond the tuned ×0.8 PID of the min-power family?
name: residual-soft-twist-fade025-metric-ea
base: [results/ablation/residual_soft_fast_twist_fade025_metric_x2y15_ea.yaml, results/ablation/residual_soft_fast_twist_fade025_metric_x2y2_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
