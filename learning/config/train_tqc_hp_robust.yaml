# TQC-HP for model mismatch (sweeps/robust_tqc_hp.yaml runs it over seeds): the shipped
# TQC-HP recipe, trained on a randomised vehicle with actuation delay, observing its
# pose-error integral as well.
base: learning/config/train_tqc_hp.yaml
name: tqc-hp-robust
env:
  observation: integral          # + the pose-error integral near the goal (controller_node/task.py)
  domain_randomization: true     # a new model every episode, demonstrations included
  randomization: {mass: 0.15, buoyancy: 0.15, damping: 0.15, thrust: 0.15,
                  current: 0.2, failed_thruster: 0.2}
  actuation_delay_s: [0.0, 0.05] # each command reaches the thrusters 0-50 ms into its step
