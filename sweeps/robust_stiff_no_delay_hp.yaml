# TQC-HP robust trained without delay and seeded by the attitude-stiff PID
# (results/ablation/robust_stiff_no_delay_hp.yaml) over seeds 1-2, two runs side by side,
# evaluated on the grid, the goal protocol and every robustness case
# (results/sweeps/robust-stiff-no-delay-hp.md).
name: robust-stiff-no-delay-hp
base: results/ablation/robust_stiff_no_delay_hp.yaml
seeds: [1, 2]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
