# robust_hp_seeding_ea.yaml seeded by TQC-HP robust's demonstrator at 0.6 ν_max rather than the
# tuned PID at 0.7 (sweeps/robust_weights_demo.yaml). On the nominal grid that demonstrator
# draws less power than the tuned PID at 0.7 and is closer in z and θ
# (learning/config/pid_demo_hp_robust.yaml).
base: results/ablation/robust_hp_seeding_ea.yaml
name: robust-stiff-demo-ea
demonstrations:
  demonstrator_gains: learning/config/pid_demo_hp_robust.yaml
  demonstrator_twist_limit_scale: 0.6
