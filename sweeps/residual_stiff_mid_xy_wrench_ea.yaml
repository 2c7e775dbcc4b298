# The wrench residual on the attitude-stiff PID at 0.75 ν_max with x's error weighted
# 2.25× and y's 1.25× (results/ablation/residual_stiff_mid_xy_wrench_ea.yaml), and the
# same with the watts weighed a third (residual_stiff_mid_xy_cheap_wrench_ea.yaml), over
# seeds 1-3, six runs side by side, each evaluated on the grid: is the learned part
# beyond the min-power PID family's front?
name: residual-stiff-mid-xy-wrench-ea
base: [results/ablation/residual_stiff_mid_xy_wrench_ea.yaml, results/ablation/residual_stiff_mid_xy_cheap_wrench_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
