# TQC-HP for the BlueROV2 Heavy (make train-hp VEHICLE=bluerov2_heavy): MOLA's recipe,
# seeded by this vehicle's attitude-stiff PID (pid_demo_hp_bluerov2_heavy.yaml).
base: learning/config/train_tqc_hp.yaml
name: tqc-hp-bluerov2_heavy
demonstrations:
  demonstrator_gains: learning/config/pid_demo_hp_bluerov2_heavy.yaml
env:
  vehicle: bluerov2_heavy
