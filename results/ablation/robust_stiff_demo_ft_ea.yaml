# robust_stiff_demo_ea.yaml with a thruster failed in half the episodes rather than 3 in 10:
# that recipe settles only 92.7 % of the grid with its worst failed thruster
# (sweeps/robust_ft_demo_ea.yaml).
base: results/ablation/robust_stiff_demo_ea.yaml
name: robust-stiff-demo-ft-ea
env:
  randomization: {failed_thruster: 0.5}
