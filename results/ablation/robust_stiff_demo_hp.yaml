# robust_step_delay_hp.yaml seeded by the attitude-stiff PID of the shipped TQC-HP, whose
# doubled angular inner loop chatters under actuation delay (sweeps/robust_tqc_hp.yaml).
base: results/ablation/robust_step_delay_hp.yaml
name: robust-stiff-demo-hp
demonstrations:
  demonstrator_gains: learning/config/pid_demo_hp.yaml
