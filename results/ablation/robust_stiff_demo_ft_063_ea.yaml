# robust_stiff_demo_ft_ea.yaml seeded by the demonstrator at 0.63 ν_max: between 0.6
# (92 W, weak with the payload) and 0.65 (103 W, short of -25 % power on the mean over seeds)
# (sweeps/robust_ft_063_ea_seeds.yaml).
base: results/ablation/robust_stiff_demo_ft_ea.yaml
name: robust-stiff-demo-ft-063-ea
demonstrations:
  demonstrator_twist_limit_scale: 0.63
