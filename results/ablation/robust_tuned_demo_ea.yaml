# The first TQC-EA recipe for model mismatch (sweeps/robust_tqc.yaml runs it over seeds): the
# shipped TQC-EA recipe, seeded by the tuned PID at 0.7 ν_max, on the randomised vehicle of
# robust_steady_delay_hp.yaml, with its steady delay and the integral observation, and a
# thruster failed in 3 of 10 episodes rather than 2.
base: learning/config/train_tqc_ea.yaml
name: robust-tuned-demo-ea
env:
  observation: integral
  domain_randomization: true
  randomization: {mass: 0.15, buoyancy: 0.15, damping: 0.15, thrust: 0.15,
                  current: 0.2, failed_thruster: 0.3}
  # A steady delay per episode, 0-40 ms, plus 0-10 ms of jitter per step
  # (robust_steady_delay_hp.yaml; results/ablation/robust_step_delay_ea.yaml draws it per step).
  latency: {delay_s: [0.0, 0.04], jitter_s: 0.01}
