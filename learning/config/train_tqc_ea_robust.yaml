# TQC-EA for model mismatch: the shipped TQC-EA recipe on the randomised vehicle of
# train_tqc_hp_robust.yaml, with actuation delay and the integral observation.
base: learning/config/train_tqc_ea.yaml
name: tqc-ea-robust
env:
  observation: integral
  domain_randomization: true
  randomization: {mass: 0.15, buoyancy: 0.15, damping: 0.15, thrust: 0.15,
                  current: 0.2, failed_thruster: 0.2}
  actuation_delay_s: [0.0, 0.05]
