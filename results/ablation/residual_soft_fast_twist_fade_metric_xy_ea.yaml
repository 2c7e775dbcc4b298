# results/ablation/residual_soft_fast_twist_fade_metric_ea.yaml with x's and y's squared
# errors weighted 1.5×, α = (-2.63, -2.67, -3.65, -1.71, -0.8, -1.82): the x it lacks
# against the tuned ×0.8 PID without giving back y
# (sweeps/residual_soft_fast_twist_fade_metric_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade_metric_ea.yaml
name: residual-soft-fast-twist-fade-metric-xy-ea
env:
  reward_weights: [-2.63, -2.67, -3.65, -1.71, -0.8, -1.82]
