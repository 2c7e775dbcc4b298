# The soft-approach PID at ν_max × 0.8 with a learned commanded-twist limit per DOF
# (env.residual.space: twist-limit, ν_max,eff = ν_max ⊙ 2^(a_π)), faded within the 0.25 m
# settling band, eq. 5 in Table II's units with x and y weighted 2×, at two energy
# weights, over seeds 1-3, six runs side by side, each evaluated on the grid: beyond the
# min-power family?
name: residual-soft-twist-limit-ea
base: [results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_ea.yaml, results/ablation/residual_soft_twist_limit_fade025_metric_x2y2_energy_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
