# train_tqc_hp_robust.yaml without the integral: the paper's 20-dim observation.
base: learning/config/train_tqc_hp_robust.yaml
name: robust-paper-obs-hp
env:
  observation: paper
