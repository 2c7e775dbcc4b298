# The graded surge-and-sway twist limit at α6 -2.9 with a price on each step outside the
# settling bands (env.band_penalty 1 and 4), over seeds 1-3, six runs side by side for
# 40 min, each evaluated on the grid.
name: residual-soft-graded-xy-band-ea
base: [results/ablation/residual_soft_graded_twist_limit_xy_mid_band1_ea.yaml, results/ablation/residual_soft_graded_twist_limit_xy_mid_band4_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
