# robust_tuned_demo_ea.yaml with the delay drawn anew every step, U(0, 50) ms, and a thruster
# failed in 2 of 10 episodes (sweeps/robust_step_delay_ea.yaml).
base: results/ablation/robust_tuned_demo_ea.yaml
name: robust-step-delay-ea
env:
  latency: null
  actuation_delay_s: [0.0, 0.05]
  randomization: {failed_thruster: 0.2}
