# results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_energy_ea.yaml on a base
# whose limit is already graded by the distance to go: the soft-approach PID with surge and
# sway graded per body axis, ν_max × clip((|e_i| / 1.853 m)^0.5, 0.459, 1.836), heave at
# its limit and the angular limits × 0.75 (learning/config/pid_demo_soft_graded.yaml), at
# ν_max × 0.75, min-power. The policy scales that schedule per DOF, 2^(a_π); demonstrator
# the same PID. Six runs side by side for 50 min (sweeps/residual_soft_graded_ea.yaml).
base: results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_energy_ea.yaml
name: residual-soft-graded-twist-limit-energy-ea
env:
  residual:
    gains: learning/config/pid_demo_soft_graded.yaml
    twist_limit_scale: 0.75
demonstrations:
  demonstrator_gains: learning/config/pid_demo_soft_graded.yaml
  demonstrator_twist_limit_scale: 0.75
