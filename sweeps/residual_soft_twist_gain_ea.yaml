# The soft-approach PID at ν_max × 0.8 with a learned factor on its whole commanded twist
# per DOF (env.residual.space: twist-gain, ν_d = 2^(a_π) ⊙ ν_d,PID), faded within the
# 0.25 m settling band, eq. 5 in Table II's units with x and y weighted 2×, at two energy
# weights, over seeds 1-3, six runs side by side, each evaluated on the grid: beyond the
# min-power family with a margin in t_s?
name: residual-soft-twist-gain-ea
base: [results/ablation/residual_soft_twist_gain_fade025_metric_x2y2_energy_ea.yaml, results/ablation/residual_soft_twist_gain_fade025_metric_x2y2_frugal_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
