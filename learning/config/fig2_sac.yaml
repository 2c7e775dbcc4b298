# Fig. 2: sac on the from-scratch TQC-HP run's (results/ablation/v2_hp.yaml) env, reward, seed, network and step budget (make fig2).
name: fig2-sac
algo: sac
seed: 1
n_envs: 16
total_env_steps: 400000   # the TQC-HP v2 run's budget (results/fig2/tqc_meta.json)
gradient_steps: 4          # per batched env step of 16 envs: update-to-data ratio 0.25
batch_size: 256
learning_rate: 0.0005
buffer_size: 1000000
learning_starts: 5000
gamma: 0.98
tau: 0.005
net_arch: [256, 256]
torch_threads: 1
checkpoint_every: 50000
log_every: 10000
env:
  reward: tqc-hp
  reward_scale: 0.1        # constant positive rescaling of eq. 5 (keeps Q values O(100))
  start_distribution: wide
  domain_randomization: false
