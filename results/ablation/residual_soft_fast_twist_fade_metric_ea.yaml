# results/ablation/residual_soft_fast_twist_fade_ea.yaml with eq. 5 in the units Table II
# scores (env.reward_form: metric: squared errors and the thrusters' watts, which the
# min-power allocation it flies minimises, in place of |e| and Σ|a|). Each α is set so that
# its term adds up, over the base PID's own flights from the wide starts, to what the
# paper-form term does with α = (-4, -4, -3, -1.7, -0.8, -0.3)
# (sweeps/residual_soft_fast_twist_fade_metric_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade_ea.yaml
name: residual-soft-fast-twist-fade-metric-ea
env:
  reward_form: metric
  reward_weights: [-1.75, -1.78, -3.65, -1.71, -0.8, -1.82]
