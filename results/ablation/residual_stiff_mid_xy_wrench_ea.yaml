# The wrench residual on the attitude-stiff PID at 0.75 ν_max with x weighted over θ
# (results/ablation/residual_stiff_mid_x_wrench_ea.yaml) bought 0.012 m of x for 3.6 W and
# left y 0.001-0.003 m worse than the tuned PID at 0.8 ν_max. This weighs x's error 2.25×
# and y's 1.25×, α = (−9, −5, −3, −1.2, −0.8, −0.15), in 45 min so that six runs side by
# side end in the hour (docs/training.md, "Towards the front";
# sweeps/residual_stiff_mid_xy_wrench_ea.yaml).
base: results/ablation/residual_stiff_mid_x_wrench_ea.yaml
name: residual-stiff-mid-xy-wrench-ea
max_wall_time_s: 2700      # 45 min, seeding included: six runs side by side
env:
  reward_weights: [-9.0, -5.0, -3.0, -1.2, -0.8, -0.15]
