# results/ablation/residual_soft_fast_twist_fade_ea.yaml with x's error weighted 1.5× and
# the energy 2×, α = (-6, -4, -3, -1.7, -0.8, -0.6): the x it lacks against the tuned ×0.8
# PID, on fewer watts (sweeps/residual_soft_fast_twist_fade_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade_ea.yaml
name: residual-soft-fast-twist-fade-x-ea
env:
  reward_weights: [-6.0, -4.0, -3.0, -1.7, -0.8, -0.6]
