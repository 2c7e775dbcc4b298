# results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_ea.yaml with the energy
# weight α6 between that recipe's -1.82 and the energy recipe's -2.6: -2.2, aimed at the
# power of the tuned PID at ν_max × 0.8 (105.4 W on the min-power grid). Six runs side by
# side for 50 min (sweeps/residual_soft_twist_limit_more_ea.yaml, seeds 4-6).
base: results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_ea.yaml
name: residual-soft-twist-limit-fade025-metric-x2y2-mid-ea
env:
  reward_weights: [-3.5, -3.56, -3.65, -1.71, -0.8, -2.2]
