# The faded surge-and-sway twist residual (results/ablation/residual_soft_twist_fade_ea.yaml)
# on the soft-approach PID at ν_max × 0.8 (residual_soft_fast_twist_fade_ea.yaml), as eq. 5
# weighs it and with x's error weighted 1.5× and the energy 2×
# (residual_soft_fast_twist_fade_x_ea.yaml), over seeds 1-3, six runs side by side, each
# evaluated on the grid: beyond the tuned ×0.8 PID of the min-power family?
name: residual-soft-fast-twist-fade-ea
base: [results/ablation/residual_soft_fast_twist_fade_ea.yaml, results/ablation/residual_soft_fast_twist_fade_x_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
