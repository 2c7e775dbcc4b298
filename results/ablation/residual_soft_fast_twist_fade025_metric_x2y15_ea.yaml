# results/ablation/residual_soft_fast_twist_fade_metric_x2y15_ea.yaml with the correction
# faded out within 0.25 m of the goal instead of 0.5 m (env.residual.fade_radius): t_s
# counts from the 0.25 m band, and within 0.5 m the soft PID's gentle kp × 0.75 approach
# was the residual's to shorten at half its κ or less. Six runs side by side for 50 min
# (sweeps/residual_soft_twist_fade025_metric_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade_metric_x2y15_ea.yaml
name: residual-soft-fast-twist-fade025-metric-x2y15-ea
env:
  residual: {fade_radius: 0.25}
