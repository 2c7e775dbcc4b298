# results/ablation/residual_soft_fast_twist_fade_xy_ea.yaml on the soft-approach PID at
# ν_max × 1 instead of × 0.8 (116.2 W: 0.785 / 0.896 / 0.274 m, 0.223 rad, 6.14 s on the
# grid, min-power). The tuned PID's x and t_s stop improving above ν_max × 1 (×1.1:
# 137.4 W, 0.766 / 0.916 / 0.286 m, 0.248 rad, 5.87 s) while its watts keep growing: a
# residual that bought what the xy recipe buys on × 0.8 (0.025 m of x, 0.3 s of t_s for
# 14 W, y kept) would be beyond it. Six runs side by side for 50 min each
# (sweeps/residual_soft_nu_twist_fade_xy_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade_xy_ea.yaml
name: residual-soft-nu10-twist-fade-xy-ea
max_wall_time_s: 3000
demonstrations:
  demonstrator_twist_limit_scale: 1.0
env:
  residual: {twist_limit_scale: 1.0}
