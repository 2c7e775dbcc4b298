# The faded surge-and-sway twist residual on the soft-approach PID at ν_max × 0.8 in Table
# II's units with x's squared error weighted 2×
# (results/ablation/residual_soft_fast_twist_fade_metric_x_ea.yaml), over seeds 1-3, three
# runs side by side, each evaluated on the grid: beyond the tuned ×0.8 PID of the
# min-power family?
name: residual-soft-fast-twist-fade-metric-x-ea
base: results/ablation/residual_soft_fast_twist_fade_metric_x_ea.yaml
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.66
