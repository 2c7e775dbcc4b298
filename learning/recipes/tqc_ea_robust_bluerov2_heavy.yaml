# TQC-EA for the BlueROV2 Heavy under model mismatch (shipped as tqc-ea-robust; make train
# POLICY=tqc-ea-robust VEHICLE=bluerov2_heavy): tqc-hp-robust's recipe for this vehicle with
# the paper's TQC-EA reward (Table I), a residual on its shipped PID flown at nu_max x 0.6
# (controller_node/config/pid_bluerov2_heavy.yaml, env.residual.twist_limit_scale: 28 % less
# power than at x 1 on the grid, position RMSE +6 %), on a vehicle drawn anew every episode
# (+-15 % model, a 0.2 m/s current, a failed thruster in 20 % of the episodes) with a steady
# 0-40 ms actuation delay and 10 ms of jitter. 30 min on 2 CPU cores. The shipped copy
# flies the same network on its base at nu_max x 0.55 (ship_base_twist_limit_scale): at
# x 0.6 its three seeds drew 24.1 % less power than the tuned PID, at x 0.55 31.1 %.
name: tqc-ea-robust-bluerov2_heavy
algo: tqc
seed: 1
n_envs: 16
total_env_steps: 1000000
max_wall_time_s: 1800
gradient_steps: 4
batch_size: 256
learning_rate: 0.0003
learning_rate_final: 0.0001
buffer_size: 1000000
learning_starts: 0
gamma: 0.99
tau: 0.005
net_arch:
  pi: [400, 300]
  qf: [256, 256]
torch_threads: 1
checkpoint_every: 20000
log_every: 10000
ship_base_twist_limit_scale: 0.55
top_quantiles_to_drop_per_net: 5
n_quantiles: 25
n_critics: 2
n_steps: 8
ent_coef: auto_0.01
demonstrations:
  episodes_per_env: 2
  dagger_iterations: 0
  bc_steps: 2000
  bc_log_std: -2.0
  actor_frozen_env_steps: 40000
  actor_learning_rate_scale: 0.1
  bc_weight: 5.0
  bc_weight_until_env_steps: 3000000
  bc_saturation_weight: 0.0
  demonstrator_twist_limit_scale: 0.6
  demonstrator_gains: controller_node/config/pid_bluerov2_heavy.yaml
env:
  reward: tqc-ea
  reward_scale: 0.1
  start_distribution: wide
  domain_randomization: true
  vehicle: bluerov2_heavy
  residual:
    gains: controller_node/config/pid_bluerov2_heavy.yaml
    scale: 0.5
    twist_limit_scale: 0.6
  observation: integral
  randomization:
    mass: 0.15
    buoyancy: 0.15
    damping: 0.15
    thrust: 0.15
    current: 0.2
    failed_thruster: 0.2
  latency:
    delay_s: [0.0, 0.04]
    jitter_s: 0.01
