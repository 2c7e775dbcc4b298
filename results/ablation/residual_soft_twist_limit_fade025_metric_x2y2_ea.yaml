# results/ablation/residual_soft_fast_twist_fade025_metric_x2y2_ea.yaml with the policy
# setting the soft-approach PID's commanded-twist limit per DOF instead of correcting its
# command: ν_max,eff = ν_max ⊙ 2^(a_π), κ = 1, on all six DOFs (env.residual.space:
# twist-limit). A speed scheduled on the distance to go is the trade eq. 5 favours (drag
# power grows as the cube of the speed, the squared error a faster run saves is largest
# far away), and this space makes it a function of the observed distance to learn.
# Six runs side by side for 50 min (sweeps/residual_soft_twist_limit_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_fast_twist_fade025_metric_x2y2_ea.yaml
name: residual-soft-twist-limit-fade025-metric-x2y2-ea
env:
  residual:
    space: twist-limit
    dofs: [surge, sway, heave, roll, pitch, yaw]
