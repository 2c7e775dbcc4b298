# The faded surge-and-sway twist residual on the soft-approach PID at ν_max × 0.8 with
# eq. 5 in Table II's units (results/ablation/residual_soft_fast_twist_fade_metric_ea.yaml)
# and with x and y weighted 1.5× (residual_soft_fast_twist_fade_metric_xy_ea.yaml), over
# seeds 1-3, six runs side by side, each evaluated on the grid: beyond the tuned ×0.8 PID
# of the min-power family?
name: residual-soft-fast-twist-fade-metric-ea
base: [results/ablation/residual_soft_fast_twist_fade_metric_ea.yaml, results/ablation/residual_soft_fast_twist_fade_metric_xy_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
