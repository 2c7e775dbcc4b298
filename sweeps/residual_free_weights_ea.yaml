# The freer TQC-EA residual with x, z, θ and energy weighted 1.5x
# (results/ablation/residual_free_weights_ea.yaml) over seeds 1-3, three runs side by
# side, each evaluated on the grid.
name: residual-free-weights-ea
base: results/ablation/residual_free_weights_ea.yaml
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.66
