# TQC-HP robust trained without actuation delay (results/ablation/robust_no_delay_hp.yaml)
# over seeds, evaluated on the grid, the goal protocol and every robustness case; the delay
# is compensated at run time (controller_node --compensate-delay). Seed 1 is
# sweeps/robust_levers.yaml's trial (results/sweeps/robust-no-delay-hp.md).
name: robust-no-delay-hp
base: results/ablation/robust_no_delay_hp.yaml
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
