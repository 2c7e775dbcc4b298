# The faded surge-and-sway twist residual on eq. 5 in Table II's units with x weighted:
# 2× and y 1.5× on the soft-approach PID at ν_max × 0.8
# (results/ablation/residual_soft_fast_twist_fade_metric_x2y15_ea.yaml), and 1.5× on it
# at ν_max × 0.85 (residual_soft_nu085_twist_fade_metric_ea.yaml), over seeds 1-3, six
# runs side by side, each evaluated on the grid: beyond the tuned ×0.8 PID of the
# min-power family?
name: residual-soft-twist-fade-metric-x-weights-ea
base: [results/ablation/residual_soft_fast_twist_fade_metric_x2y15_ea.yaml, results/ablation/residual_soft_nu085_twist_fade_metric_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
