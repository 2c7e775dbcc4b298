# residual_metric_ea.yaml with x's error weighted 2x and y's 0.5x: x is the metric every
# residual loses to the PID family, y the one it has to spare (docs/training.md,
# "Towards the front"; sweeps/residual_metric_x_ea.yaml, seeds 1-3).
base: results/ablation/residual_metric_ea.yaml
name: residual-metric-x-ea
env:
  reward_weights: [-3.4, -0.9, -3.4, -1.8, -0.8, -1.8]
