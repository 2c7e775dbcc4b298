# results/ablation/residual_soft_twist_fade_ea.yaml with eq. 5's energy weight α6 at -0.9,
# three times Table I's, against the watts the free actor spent on a faster transit
# (sweeps/residual_soft_twist_fade_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_twist_fade_ea.yaml
name: residual-soft-twist-fade-energy-ea
env:
  reward_weights: [-4.0, -4.0, -3.0, -1.7, -0.8, -0.9]
