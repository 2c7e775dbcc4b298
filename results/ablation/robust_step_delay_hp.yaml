# robust_steady_delay_hp.yaml with the delay drawn anew every step, U(0, 50) ms, instead of a
# steady delay per episode with jitter (sweeps/robust_step_delay_hp.yaml).
base: results/ablation/robust_steady_delay_hp.yaml
name: robust-step-delay-hp
env:
  latency: null
  actuation_delay_s: [0.0, 0.05]
