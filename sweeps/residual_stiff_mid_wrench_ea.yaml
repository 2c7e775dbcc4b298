# The wrench residual on the attitude-stiff PID at 0.75 ν_max, the actor let go, as eq. 5
# weighs it and with x weighted over θ (results/ablation/residual_stiff_mid_wrench_ea.yaml,
# residual_stiff_mid_x_wrench_ea.yaml), over seeds 1-3, six runs side by side, each
# evaluated on the grid: is the learned part beyond the min-power PID family's front?
name: residual-stiff-mid-wrench-ea
base: [results/ablation/residual_stiff_mid_wrench_ea.yaml, results/ablation/residual_stiff_mid_x_wrench_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
