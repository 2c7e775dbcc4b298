# TQC-EA as a residual on the delay-tolerant attitude-stiff PID at 0.7 ν_max (98.8 W,
# -27 % against the tuned PID on the grid; controller_node/residual.py): the robust TQC-EA
# recipe of robust_stiff_demo_ft_063_ea.yaml, flying a = clip(a_PID + 0.5 a_π, -1, 1)
# instead of a clone of that PID (docs/training.md, "Residual policies"; = the shipped
# learning/config/train_tqc_ea_robust.yaml; sweeps/residual_tqc_ea.yaml, seeds 1-3).
base: results/ablation/robust_stiff_demo_ft_063_ea.yaml
name: residual-ea
max_wall_time_s: 2400      # 40 min, seeding included
demonstrations:
  episodes_per_env: 2
  dagger_iterations: 0     # the PID's flights label a_π = 0: nothing else to clone
  bc_steps: 2000
  bc_saturation_weight: 0.0
  bc_weight: 5.0
  demonstrator_twist_limit_scale: 0.7
env:
  residual: {gains: learning/config/pid_demo_hp_robust.yaml, scale: 0.5, twist_limit_scale: 0.7}
