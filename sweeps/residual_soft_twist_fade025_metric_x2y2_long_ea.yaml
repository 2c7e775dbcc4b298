# The faded surge-and-sway twist residual in Table II's units, x and y weighted 2×, faded
# within the 0.25 m settling band, on the soft-approach PID at ν_max × 0.8, trained for
# 60 min per seed (results/ablation/residual_soft_fast_twist_fade025_metric_x2y2_long_ea.yaml),
# seeds 1-3, three runs side by side, each evaluated on the grid.
name: residual-soft-twist-fade025-metric-x2y2-long-ea
base: results/ablation/residual_soft_fast_twist_fade025_metric_x2y2_long_ea.yaml
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.66
