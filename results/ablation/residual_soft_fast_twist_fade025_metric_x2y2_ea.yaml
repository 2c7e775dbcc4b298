# results/ablation/residual_soft_fast_twist_fade025_metric_x2y15_ea.yaml with y's squared
# error weighted 2× as x's, α = (-3.5, -3.56, -3.65, -1.71, -0.8, -1.82): surge and sway
# share the four horizontal thrusters, so a faster run in x costs y. Six runs side by side
# for 50 min (sweeps/residual_soft_twist_fade025_metric_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade025_metric_x2y15_ea.yaml
name: residual-soft-fast-twist-fade025-metric-x2y2-ea
env:
  reward_weights: [-3.5, -3.56, -3.65, -1.71, -0.8, -1.82]
