# TQC-HP for model mismatch, seeded by a clone of its demonstrator (sweeps/robust_tqc.yaml
# runs it over seeds): the paper's TQC-HP recipe, trained on a randomised vehicle with
# actuation delay, observing its pose-error integral as well, and seeded by a demonstrator
# that tolerates the delay. learning/config/train_tqc_hp_robust.yaml, the shipped
# tqc-hp-robust, flies a residual on that demonstrator instead (residual_hp.yaml).
base: learning/config/train_tqc_hp.yaml
name: robust-steady-delay-hp
demonstrations:
  # The attitude-stiff PID's doubled angular inner loop chatters under 20-50 ms of delay
  # (1140 W against 131 W): this one stiffens the angular outer loop and heave only
  # (learning/pid_demonstrator.py --inner-angular 1 --inner-heave 1.5; docs/training.md).
  demonstrator_gains: learning/config/pid_demo_hp_robust.yaml
env:
  observation: integral          # + the pose-error integral near the goal (controller_node/task.py)
  domain_randomization: true     # a new model every episode, demonstrations included
  randomization: {mass: 0.15, buoyancy: 0.15, damping: 0.15, thrust: 0.15,
                  current: 0.2, failed_thruster: 0.2}
  # A steady delay per episode, 0-40 ms, plus 0-10 ms of jitter per step: a delay drawn
  # anew every step averages out, and that policy chatters at a steady 40-50 ms
  # (results/ablation/robust_step_delay_hp.yaml).
  latency: {delay_s: [0.0, 0.04], jitter_s: 0.01}
