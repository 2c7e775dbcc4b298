# results/ablation/residual_soft_twist_gain_fade025_metric_x2y2_energy_ea.yaml with the
# energy weight α6 raised from -2.6 to -3.2: the same space aimed at the power of the
# PIDs at ν_max × 0.7 (about 92 W on the grid). Six runs side by side for 50 min
# (sweeps/residual_soft_twist_gain_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_twist_gain_fade025_metric_x2y2_energy_ea.yaml
name: residual-soft-twist-gain-fade025-metric-x2y2-frugal-ea
env:
  reward_weights: [-3.5, -3.56, -3.65, -1.71, -0.8, -3.2]
