# The wrench residual on the attitude-stiff PID with the actor let go
# (results/ablation/residual_stiff_wrench_free_ea.yaml) over seeds 1-3, three runs side by
# side, each evaluated on the grid.
name: residual-stiff-wrench-free-ea
base: results/ablation/residual_stiff_wrench_free_ea.yaml
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.66
