algo: tqc
batch_size: 256
buffer_size: 1000000
checkpoint_every: 20000
demonstrations:
  actor_frozen_env_steps: 40000
  actor_learning_rate_scale: 0.1
  bc_log_std: -2.0
  bc_saturation_weight: 0.0
  bc_steps: 2000
  bc_weight: 5.0
  bc_weight_until_env_steps: 3000000
  dagger_iterations: 0
  demonstrator_gains: controller_node/config/pid_bluerov2_heavy.yaml
  demonstrator_twist_limit_scale: 0.6
  episodes_per_env: 2
ent_coef: auto_0.01
env:
  domain_randomization: true
  latency:
    delay_s:
    - 0.0
    - 0.04
    jitter_s: 0.01
  observation: integral
  randomization:
    buoyancy: 0.15
    current: 0.2
    damping: 0.15
    failed_thruster: 0.2
    mass: 0.15
    thrust: 0.15
  residual:
    gains: controller_node/config/pid_bluerov2_heavy.yaml
    scale: 0.5
    twist_limit_scale: 0.6
  reward: tqc-ea
  reward_scale: 0.1
  start_distribution: wide
  vehicle: bluerov2_heavy
gamma: 0.99
gradient_steps: 4
learning_rate: 0.0003
learning_rate_final: 0.0001
learning_starts: 0
log_every: 10000
max_wall_time_s: 1800
n_critics: 2
n_envs: 16
n_quantiles: 25
n_steps: 8
name: tqc-ea-robust-bluerov2_heavy
net_arch:
  pi:
  - 400
  - 300
  qf:
  - 256
  - 256
seed: 1
tau: 0.005
top_quantiles_to_drop_per_net: 5
torch_threads: 1
total_env_steps: 1000000
ship_base_twist_limit_scale: 0.55
