# The freer TQC-EA residual on eq. 5 in Table II's units with x weighted 2x and y 0.5x
# (results/ablation/residual_metric_x_ea.yaml) over seeds 1-3, three runs side by side,
# each evaluated on the grid.
name: residual-metric-x-ea
base: results/ablation/residual_metric_x_ea.yaml
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.66
