# residual_free_ea.yaml with eq. 5 in the units Table II scores (env.reward_form: metric,
# controller_node/task.py reward_metric): squared position and attitude errors and the
# thrusters' watts in place of eq. 5's |e| and Σ|a|. Each α is set so that its term adds
# up, over the base PID's own flights from the wide starts, to what the paper's TQC-EA
# term does (z's twice as much error weight: its squares are small). docs/training.md,
# "Towards the front"; sweeps/residual_metric_ea.yaml, seeds 1-3.
base: results/ablation/residual_free_ea.yaml
name: residual-metric-ea
env:
  reward_form: metric
  reward_weights: [-1.7, -1.8, -3.4, -1.8, -0.8, -1.8]
