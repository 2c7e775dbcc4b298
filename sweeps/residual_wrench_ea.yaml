# The freer TQC-EA residual in the wrench space on the min-power allocation
# (results/ablation/residual_wrench_ea.yaml) over seeds 1-3, three runs side by side,
# each evaluated on the grid: is the learned part beyond the min-power PID family's front?
name: residual-wrench-ea
base: results/ablation/residual_wrench_ea.yaml
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.66
