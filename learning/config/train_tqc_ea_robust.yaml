# TQC-EA for model mismatch (shipped as tqc-ea-robust; sweeps/robust_ft_063_ea_seeds.yaml runs
# it over seeds, results/ablation/robust_stiff_demo_ft_063_ea.yaml is the same recipe as the
# last of its ablation rows, docs/training.md "Trained for mismatch"): the shipped TQC-EA
# recipe on the randomised vehicle of train_tqc_hp_robust.yaml, with its steady delay and the
# integral observation, seeded as TQC-HP is by TQC-HP robust's demonstrator at 0.63 ν_max.
base: learning/config/train_tqc_ea.yaml
name: tqc-ea-robust
net_arch: {pi: [400, 300], qf: [256, 256]}
demonstrations:
  dagger_iterations: 24
  bc_saturation_weight: 1.0            # the hinge on the clone's saturated actions
  bc_weight_until_env_steps: 3000000   # w falls to 0 at 3 M env steps, not 1 M
  demonstrator_gains: learning/config/pid_demo_hp_robust.yaml
  demonstrator_twist_limit_scale: 0.63   # between 0.6 (weak with a payload) and 0.65 (-24.7 % power)
env:
  observation: integral
  domain_randomization: true
  # A thruster failed in half the episodes: in 3 of 10 the worst failed thruster settled
  # 73-100 % of the grid over seeds (results/ablation/robust_tuned_demo_ea.yaml).
  randomization: {mass: 0.15, buoyancy: 0.15, damping: 0.15, thrust: 0.15,
                  current: 0.2, failed_thruster: 0.5}
  # A steady delay per episode, 0-40 ms, plus 0-10 ms of jitter per step
  # (train_tqc_hp_robust.yaml; results/ablation/robust_step_delay_ea.yaml draws it per step).
  latency: {delay_s: [0.0, 0.04], jitter_s: 0.01}
