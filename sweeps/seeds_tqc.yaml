# The shipped paper recipes, TQC-HP and TQC-EA (learning/config/train_tqc_{hp,ea}.yaml),
# over seeds, each evaluated on the grid, the goal protocol and every robustness case.
# Each trial is one hour of training, seeding included, on one core: a 2-core machine runs
# two at a time (or RAY_ADDRESS=... for a cluster). Seed 1 of each is the shipped policy:
# --adopt evaluates it as that trial instead of training it again.
name: seeds-tqc
base: [learning/config/train_tqc_hp.yaml, learning/config/train_tqc_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
