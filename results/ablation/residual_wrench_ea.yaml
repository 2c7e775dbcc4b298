# The freer TQC-EA residual (results/ablation/residual_free_ea.yaml) acting on its PID's
# body wrench instead of the thrusters' PWM: τ = clip(τ_PID + 0.5 a_π ⊙ τ_max, ±τ_max),
# flown by the min-power allocation (controller_node/residual.py, space wrench). The policy
# has 6 outputs, one per DOF; how the 8 thrusters share them is the allocator's. Judged
# against the PID family flying the same allocation (docs/training.md, "Towards the
# front"; sweeps/residual_wrench_ea.yaml, seeds 1-3).
base: results/ablation/residual_free_ea.yaml
name: residual-wrench-ea
env:
  residual: {gains: learning/config/pid_demo_hp_robust.yaml, scale: 0.5, twist_limit_scale: 0.7,
             space: wrench, allocation: min-power}
