# robust_stiff_demo_ft_ea.yaml seeded by the demonstrator at 0.65 ν_max rather than 0.6:
# a little faster and stronger, between it and the tuned PID at 0.7 (sweeps/robust_ft_demo_ea.yaml).
base: results/ablation/robust_stiff_demo_ft_ea.yaml
name: robust-stiff-demo-ft-065-ea
demonstrations:
  demonstrator_twist_limit_scale: 0.65
