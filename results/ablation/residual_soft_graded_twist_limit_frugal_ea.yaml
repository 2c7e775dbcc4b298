# results/ablation/residual_soft_graded_twist_limit_energy_ea.yaml with the energy weight
# α6 raised from -2.6 to -3.2: the graded schedule learned at fewer watts. Six runs side by
# side for 50 min (sweeps/residual_soft_graded_ea.yaml).
base: results/ablation/residual_soft_graded_twist_limit_energy_ea.yaml
name: residual-soft-graded-twist-limit-frugal-ea
env:
  reward_weights: [-3.5, -3.56, -3.65, -1.71, -0.8, -3.2]
