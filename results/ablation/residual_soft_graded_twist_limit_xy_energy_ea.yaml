# results/ablation/residual_soft_graded_twist_limit_energy_ea.yaml with the correction on
# surge and sway alone (env.residual.dofs): heave and the angular DOFs fly the graded base's
# own limits, where the policy on all six gave away z and θ for x and t_s. 40 min each, six
# runs side by side (sweeps/residual_soft_graded_xy_ea.yaml).
base: results/ablation/residual_soft_graded_twist_limit_energy_ea.yaml
name: residual-soft-graded-twist-limit-xy-energy-ea
max_wall_time_s: 2400
env:
  residual:
    dofs: [surge, sway]
