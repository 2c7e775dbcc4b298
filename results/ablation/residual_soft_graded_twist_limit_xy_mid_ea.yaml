# results/ablation/residual_soft_graded_twist_limit_xy_energy_ea.yaml with the energy weight
# α6 raised from -2.6 to -2.9, between it and the frugal -3.2. 40 min each, six runs side by
# side (sweeps/residual_soft_graded_xy_ea.yaml).
base: results/ablation/residual_soft_graded_twist_limit_xy_energy_ea.yaml
name: residual-soft-graded-twist-limit-xy-mid-ea
env:
  reward_weights: [-3.5, -3.56, -3.65, -1.71, -0.8, -2.9]
