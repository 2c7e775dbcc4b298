# results/ablation/residual_soft_nu10_twist_fade_xy_ea.yaml on the soft-approach PID at
# ν_max × 1.1 (122.8 W: 0.780 / 0.900 / 0.277 m, 0.223 rad, 6.06 s on the grid,
# min-power), against the tuned ×1.2 PID (143.9 W: 0.766 / 0.917 / 0.287 m, 0.247 rad,
# 5.81 s): 21 W to buy 0.015 m of x and 0.26 s of t_s with
# (sweeps/residual_soft_nu_twist_fade_xy_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_nu10_twist_fade_xy_ea.yaml
name: residual-soft-nu11-twist-fade-xy-ea
demonstrations:
  demonstrator_twist_limit_scale: 1.1
env:
  residual: {twist_limit_scale: 1.1}
