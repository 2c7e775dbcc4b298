# The clone-seeded robust TQC-HP recipe (results/ablation/robust_steady_delay_hp.yaml) and the first robust
# TQC-EA recipe (results/ablation/robust_tuned_demo_ea.yaml) over seeds, each evaluated on the
# grid, the goal protocol and every robustness case (results/sweeps/robust-tqc.md; the shipped
# TQC-EA robust recipe's seeds: sweeps/robust_ft_063_ea_seeds.yaml). Trials start seed by
# seed: a sweep stopped and started again resumes where it stopped.
name: robust-tqc
base: [results/ablation/robust_steady_delay_hp.yaml, results/ablation/robust_tuned_demo_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
