# Ablation: TQC-EA stage 2 of 2, stage 1 trained on for 45 min more from its final networks (previously shipped; README, "Ablation").
name: tqc-ea-cover-ft
algo: tqc
seed: 1
n_envs: 16
total_env_steps: 480000
max_wall_time_s: 2700     # 45 min on top of the source run's hour
init_from: runs/tqc-ea-cover/final_model.zip   # stage 1: ablation_cover_ea_stage1.yaml
gradient_steps: 4          # per batched env step of 16 envs: update-to-data ratio 0.25
batch_size: 256
learning_rate: 0.0005
buffer_size: 1000000
learning_starts: 5000
gamma: 0.98
tau: 0.005
net_arch: [256, 256]
torch_threads: 1
checkpoint_every: 40000
log_every: 10000
top_quantiles_to_drop_per_net: 2
n_quantiles: 25
n_critics: 2
env:
  reward: tqc-ea
  reward_scale: 0.1        # constant positive rescaling of eq. 5 (keeps Q values O(100))
  start_distribution: cover      # task.sample_starts_cover: the grid's attitudes too
  domain_randomization: false
