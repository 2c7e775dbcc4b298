# results/ablation/residual_soft_fast_twist_fade_metric_x_ea.yaml with y's squared error
# weighted 1.5× as well, α = (-3.5, -2.67, -3.65, -1.71, -0.8, -1.82): x weighted 2× won x
# and watts against the tuned ×0.8 PID and gave back y and t_s; x and y weighted 1.5×
# kept y and bought t_s. Six runs side by side for 50 min
# (sweeps/residual_soft_twist_fade_metric_x_weights_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade_metric_x_ea.yaml
name: residual-soft-fast-twist-fade-metric-x2y15-ea
max_wall_time_s: 3000
env:
  reward_weights: [-3.5, -2.67, -3.65, -1.71, -0.8, -1.82]
