# train_tqc_hp_robust.yaml seeded by the attitude-stiff PID of the shipped TQC-HP, whose
# doubled angular inner loop chatters under actuation delay (sweeps/robust_tqc_hp.yaml).
base: learning/config/train_tqc_hp_robust.yaml
name: robust-stiff-demo-hp
demonstrations:
  demonstrator_gains: learning/config/pid_demo_hp.yaml
