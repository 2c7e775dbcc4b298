# The faded surge-and-sway twist residual with x's and y's errors weighted 1.5× and the
# energy 3× on the soft-approach PID at ν_max × 1 and × 1.1
# (results/ablation/residual_soft_nu10_twist_fade_xy_ea.yaml, ..._nu11_...), over seeds
# 1-3, six runs side by side, each evaluated on the grid: beyond the tuned ×1.1 or ×1.2
# PID of the min-power family, where the tuned PID's x and t_s have stopped improving?
name: residual-soft-nu-twist-fade-xy-ea
base: [results/ablation/residual_soft_nu10_twist_fade_xy_ea.yaml, results/ablation/residual_soft_nu11_twist_fade_xy_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
