# Two trials of a few hundred steps each: the sweep runner end to end, small enough for CI.
#   make sweep SWEEP=sweeps/smoke.yaml
name: smoke
base: learning/recipes/tqc_hp.yaml
seeds: [1, 2]
set:
  total_env_steps: 400
  max_wall_time_s: 120
  n_envs: 4
  batch_size: 32
  checkpoint_every: 100000
  log_every: 1000
  net_arch: [16, 16]
  demonstrations: null
protocols: [grid]
cpus_per_trial: 1
