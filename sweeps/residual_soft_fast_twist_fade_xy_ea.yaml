# The faded surge-and-sway twist residual on the soft-approach PID at ν_max × 0.8 with x's
# and y's errors weighted 1.5× and the energy 3×
# (results/ablation/residual_soft_fast_twist_fade_xy_ea.yaml), over seeds 1-3, three runs
# side by side, each evaluated on the grid: beyond the tuned ×0.8 PID of the min-power
# family?
name: residual-soft-fast-twist-fade-xy-ea
base: results/ablation/residual_soft_fast_twist_fade_xy_ea.yaml
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.66
