# The twist residual with κ = 1 on the translational DOFs only (dofs: surge, sway, heave;
# attitude is the stiff loop's, so the roll, pitch and yaw channels through which the
# 6-DOF κ = 1 recipe chattered are gone), the actor free, on the attitude-stiff PID with
# its translational outer kp × 0.75 at ν_max × 0.75 (learning/config/pid_demo_soft.yaml,
# min-power: 93.0 W on the grid, closer than the family's ×0.7 PID in all five metrics on
# the same watts), and eq. 5's energy weight α6 at Table I's -0.3 (docs/training.md,
# "The outer loop's gain"; sweeps/residual_soft_twist_ea.yaml, seeds 1-3).
base: results/ablation/residual_stiff_twist_ea.yaml
name: residual-soft-twist-ea
max_wall_time_s: 3000      # 50 min, seeding included: six runs side by side
demonstrations:
  demonstrator_gains: learning/config/pid_demo_soft.yaml
  demonstrator_twist_limit_scale: 0.75
env:
  residual: {gains: learning/config/pid_demo_soft.yaml, twist_limit_scale: 0.75,
             dofs: [surge, sway, heave]}
  reward_weights: [-4.0, -4.0, -3.0, -1.7, -0.8, -0.3]
