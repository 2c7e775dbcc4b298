# results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_ea.yaml with the energy
# weight α6 raised from -1.82 to -2.6: the same schedule learned at fewer watts. Six runs
# side by side for 50 min (sweeps/residual_soft_twist_limit_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_ea.yaml
name: residual-soft-twist-limit-fade025-metric-x2y2-energy-ea
env:
  reward_weights: [-3.5, -3.56, -3.65, -1.71, -0.8, -2.6]
