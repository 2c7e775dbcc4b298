# The first robust TQC-HP recipe (results/ablation/robust_stiff_demo_hp.yaml: seeded by the
# attitude-stiff PID), with and without the integral observation, each evaluated on the
# grid, the goal protocol and every robustness case (results/sweeps/robust-tqc-hp.md).
name: robust-tqc-hp
base: results/ablation/robust_stiff_demo_hp.yaml
seeds: [1]
grid: {env.observation: [integral, paper]}
protocols: [grid, goals, robustness]
cpus_per_trial: 1
