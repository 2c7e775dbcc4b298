# TQC-EA for model mismatch (shipped as tqc-ea-robust; = results/ablation/residual_ea.yaml,
# the last of its ablation rows; sweeps/residual_tqc_ea.yaml runs it over seeds 1-3;
# docs/training.md, "Residual policies"). The policy is a residual on TQC-HP robust's PID at
# 0.7 ν_max (98.8 W on the grid, -27 % against the tuned PID): the thrusters fly
# a = clip(a_PID + 0.5 a_π, -1, 1) and the policy observes a_PID
# (controller_node/residual.py). The paper's TQC-EA reward, on the randomised vehicle of
# train_tqc_hp_robust.yaml with a thruster failed in half the episodes.
base: learning/config/train_tqc_ea.yaml
name: tqc-ea-robust
max_wall_time_s: 2400      # 40 min, seeding included
net_arch: {pi: [400, 300], qf: [256, 256]}
demonstrations:
  episodes_per_env: 2
  dagger_iterations: 0     # the PID's flights label a_π = 0: nothing else to clone
  bc_steps: 2000
  bc_saturation_weight: 0.0
  bc_weight: 5.0           # the pull towards a_π = 0
  bc_weight_until_env_steps: 3000000   # w falls to 0 at 3 M env steps, not 1 M
  demonstrator_gains: learning/config/pid_demo_hp_robust.yaml
  demonstrator_twist_limit_scale: 0.7  # the residual's own PID: its flights label a_π = 0
env:
  residual: {gains: learning/config/pid_demo_hp_robust.yaml, scale: 0.5, twist_limit_scale: 0.7}
  observation: integral
  domain_randomization: true
  # A thruster failed in half the episodes (results/ablation/robust_stiff_demo_ft_ea.yaml).
  randomization: {mass: 0.15, buoyancy: 0.15, damping: 0.15, thrust: 0.15,
                  current: 0.2, failed_thruster: 0.5}
  latency: {delay_s: [0.0, 0.04], jitter_s: 0.01}
