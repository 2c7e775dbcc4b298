# The freer TQC-EA residual on eq. 5 in Table II's units
# (results/ablation/residual_metric_ea.yaml) over seeds 1-3, three runs side by side,
# each evaluated on the grid.
name: residual-metric-ea
base: results/ablation/residual_metric_ea.yaml
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.66
