# sweeps/residual_soft_twist_limit_ea.yaml's energy recipe (α6 -2.6) on three more seeds,
# 4-6, for a mean over six, and the same space at α6 -2.2 on those seeds; six runs side by
# side, each evaluated on the grid.
name: residual-soft-twist-limit-more-ea
base: [results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_energy_ea.yaml, results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_mid_ea.yaml]
seeds: [4, 5, 6]
protocols: [grid]
cpus_per_trial: 0.33
