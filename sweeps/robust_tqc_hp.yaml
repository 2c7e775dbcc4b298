# TQC-HP trained for model mismatch (learning/config/train_tqc_hp_robust.yaml), with and
# without the integral observation, each evaluated on the grid, the goal protocol and
# every robustness case. Add seeds to extend it: finished trials are skipped.
name: robust-tqc-hp
base: learning/config/train_tqc_hp_robust.yaml
seeds: [1]
grid: {env.observation: [integral, paper]}
protocols: [grid, goals, robustness]
cpus_per_trial: 1
