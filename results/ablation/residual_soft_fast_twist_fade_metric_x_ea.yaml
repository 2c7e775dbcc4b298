# results/ablation/residual_soft_fast_twist_fade_metric_ea.yaml with x's squared error
# weighted 2×, α = (-3.5, -1.78, -3.65, -1.71, -0.8, -1.82): in Table II's units the
# residual keeps y and saves watts, and x is what it lacks against the tuned ×0.8 PID.
# Three runs side by side for 25 min each, as many env steps as six for 50
# (sweeps/residual_soft_fast_twist_fade_metric_x_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade_metric_ea.yaml
name: residual-soft-fast-twist-fade-metric-x-ea
max_wall_time_s: 1500
env:
  reward_weights: [-3.5, -1.78, -3.65, -1.71, -0.8, -1.82]
