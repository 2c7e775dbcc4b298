# results/ablation/residual_soft_fast_twist_fade_metric_ea.yaml on the soft-approach PID at
# ν_max × 0.85 instead of × 0.8, between × 0.8 (98.2 W: 0.810 / 0.908 / 0.273 m, 0.227
# rad, 6.59 s) and × 0.9 (107.9 W: 0.794 / 0.899 / 0.273 m, 0.224 rad, 6.31 s), against
# the tuned ×0.8 PID (105.4 W: 0.794 / 0.914 / 0.285 m, 0.255 rad, 6.43 s). The α are
# calibrated on this base (`python -m learning.reward_calibration` on this file prints
# (-1.77, -1.79, -3.69, -1.74, -0.8, -1.76)) with x's weighted 1.5×. Six runs side by side for 50 min
# (sweeps/residual_soft_twist_fade_metric_x_weights_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade_metric_ea.yaml
name: residual-soft-nu085-twist-fade-metric-ea
max_wall_time_s: 3000
demonstrations:
  demonstrator_twist_limit_scale: 0.85
env:
  residual: {twist_limit_scale: 0.85}
  reward_weights: [-2.66, -1.79, -3.69, -1.74, -0.8, -1.76]
