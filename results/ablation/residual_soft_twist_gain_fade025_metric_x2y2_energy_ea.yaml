# results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_energy_ea.yaml with the
# policy scaling the soft-approach PID's whole outer-loop command per DOF, gains and limit
# together, instead of its limit alone: ν_d = 2^(a_π) ⊙ ν_d,PID (env.residual.space:
# twist-gain). Where the base's command is below ν_max (the approach, from about 1.2 m in
# surge and sway to the 0.25 m fade) no limit binds, so the twist-limit space can only
# slow the vehicle there; this space can also run that approach faster, where t_s is
# made. Six runs side by side for 50 min (sweeps/residual_soft_twist_gain_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_energy_ea.yaml
name: residual-soft-twist-gain-fade025-metric-x2y2-energy-ea
env:
  residual:
    space: twist-gain
