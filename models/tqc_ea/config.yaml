algo: tqc
batch_size: 256
buffer_size: 1000000
checkpoint_every: 40000
env:
  domain_randomization: false
  reward: tqc-ea
  reward_scale: 0.1
  start_distribution: cover
gamma: 0.98
gradient_steps: 4
init_from: runs/tqc-ea-cover/final_model.zip
learning_rate: 0.0005
learning_starts: 5000
log_every: 10000
max_wall_time_s: 2700
n_critics: 2
n_envs: 16
n_quantiles: 25
name: tqc-ea
net_arch:
- 256
- 256
seed: 1
tau: 0.005
top_quantiles_to_drop_per_net: 2
torch_threads: 1
total_env_steps: 480000
