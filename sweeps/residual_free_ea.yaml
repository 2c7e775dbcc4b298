# TQC-EA robust's residual with a freer actor on the nominal vehicle
# (results/ablation/residual_free_ea.yaml) over seeds 1-3, three runs side by side,
# each evaluated on the grid: does the learned part move it beyond the PID family's front?
name: residual-free-ea
base: results/ablation/residual_free_ea.yaml
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.66
