# robust_stiff_demo_hp.yaml without the integral: the paper's 20-dim observation.
base: results/ablation/robust_stiff_demo_hp.yaml
name: robust-paper-obs-hp
env:
  observation: paper
