# TQC-HP robust trained without actuation delay (results/ablation/robust_no_delay_hp.yaml)
# over seeds, evaluated on the grid, the goal protocol and every robustness case; the delay
# is compensated at run time (controller_node --compensate-delay). The shipped table
# (results/sweeps/robust-no-delay-hp.md) took seed 1 from sweeps/robust_levers.yaml: its
# trial folder copied to runs/sweeps/robust-no-delay-hp/base-seed1, which a sweep skips.
name: robust-no-delay-hp
base: results/ablation/robust_no_delay_hp.yaml
seeds: [1, 2, 3]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
