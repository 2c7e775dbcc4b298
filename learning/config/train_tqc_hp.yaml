# TQC-HP (shipped, make train-hp): TQC seeded with the flights of the attitude-stiff PID
# (config/pid_demo_hp.yaml, learning/pid_demonstrator.py), 24 DAgger iterations, the saturation
# hinge and a [400, 300] actor; 1 h on 2 CPU cores, demonstrations included
# (learning/demonstrations.py; README, "TQC"). = results/ablation/seeded_stiff_d24_sat_pi400_hp.yaml.
name: tqc-hp
algo: tqc
seed: 1
n_envs: 16
total_env_steps: 1000000   # not reached: the wall-time budget ends the run
max_wall_time_s: 3600      # at most 1 h of training, seeding included
gradient_steps: 4          # per batched env step of 16 envs: update-to-data ratio 0.25
batch_size: 256
learning_rate: 0.0003
learning_rate_final: 0.0001   # linear ramp over total_env_steps
buffer_size: 1000000
learning_starts: 0         # no random-action phase: the cloned actor flies from the start
gamma: 0.99
tau: 0.005
net_arch: {pi: [400, 300], qf: [256, 256]}
torch_threads: 1
checkpoint_every: 20000
log_every: 10000
top_quantiles_to_drop_per_net: 5   # more pessimistic critics than TQC's default 2
n_quantiles: 25
n_critics: 2
n_steps: 8                 # 8-step TD targets (0.4 s of reward before bootstrapping)
ent_coef: auto_0.01        # SB3's α = 1 start would swamp Q ~ -15 of a near-PID policy
demonstrations:
  episodes_per_env: 2      # 16 envs x 2 x 800 steps per flight set
  dagger_iterations: 24
  bc_steps: 4000
  bc_log_std: -2.0         # exploration σ ≈ 0.14 around the cloned action
  actor_frozen_env_steps: 40000     # critics learn the clone's value first
  actor_learning_rate_scale: 0.1    # the actor moves at 3e-5 → 1e-5
  bc_weight: 20.0                   # w(t): 20 at release, falling linearly ...
  bc_weight_until_env_steps: 3000000   # ... to 0 at 3 M env steps
  bc_saturation_weight: 1.0
  demonstrator_gains: learning/config/pid_demo_hp.yaml  # attitude-stiff PID
env:
  reward: tqc-hp
  reward_scale: 0.1        # constant positive rescaling of eq. 5 (keeps Q values O(100))
  start_distribution: wide
  domain_randomization: false
