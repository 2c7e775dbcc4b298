# The robust TQC-HP and TQC-EA recipes (learning/config/train_tqc_{hp,ea}_robust.yaml) over
# seeds, each evaluated on the grid, the goal protocol and every robustness case. Trials
# start seed by seed: a sweep stopped and started again resumes where it stopped.
name: robust-tqc
base: [learning/config/train_tqc_hp_robust.yaml, learning/config/train_tqc_ea_robust.yaml]
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
