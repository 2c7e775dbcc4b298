# results/ablation/residual_soft_twist_fade_ea.yaml on the soft-approach PID at ν_max × 0.8
# instead of × 0.75 (98.2 W: 0.810 / 0.908 / 0.273 m, 0.227 rad, 6.59 s on the grid,
# min-power), whose z and θ the tuned ×0.8 PID (105.4 W: 0.794 / 0.914 / 0.285 m,
# 0.255 rad, 6.43 s) does not reach: a residual that bought 0.016 m of x and 0.16 s of
# t_s for up to 7 W, and kept y, would be beyond it
# (sweeps/residual_soft_fast_twist_fade_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_twist_fade_ea.yaml
name: residual-soft-fast-twist-fade-ea
demonstrations:
  demonstrator_twist_limit_scale: 0.8
env:
  residual: {twist_limit_scale: 0.8}
