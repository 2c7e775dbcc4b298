# TQC-EA for the BlueROV2 Heavy (make train-ea VEHICLE=bluerov2_heavy): MOLA's recipe,
# seeded by this vehicle's tuned PID at 0.7 ν_max (controller_node/config/pid_bluerov2_heavy.yaml).
base: learning/config/train_tqc_ea.yaml
name: tqc-ea-bluerov2_heavy
env:
  vehicle: bluerov2_heavy
