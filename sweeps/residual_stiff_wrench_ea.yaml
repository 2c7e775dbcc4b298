# The wrench residual on the attitude-stiff PID, α6 halved
# (results/ablation/residual_stiff_wrench_ea.yaml) over seeds 1-3, three runs side by side,
# each evaluated on the grid: is the learned part beyond the min-power PID family's front?
name: residual-stiff-wrench-ea
base: results/ablation/residual_stiff_wrench_ea.yaml
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.66
