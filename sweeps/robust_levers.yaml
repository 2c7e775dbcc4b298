# Two levers on the robust recipes (results/ablation/robust_*.yaml), each evaluated on the
# grid, the goal protocol and every robustness case (results/sweeps/robust-levers.md):
# TQC-EA robust seeded as TQC-HP is, and TQC-HP robust trained without delay.
name: robust-levers
base: [results/ablation/robust_hp_seeding_ea.yaml, results/ablation/robust_no_delay_hp.yaml]
seeds: [1]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
