# The wrench residual on the attitude-stiff PID with the actor let go
# (results/ablation/residual_stiff_wrench_free_ea.yaml) at 0.75 ν_max instead of 0.7
# (min-power: 99.1 W, 0.820 / 0.916 / 0.273 m, 0.229 rad, 6.57 s on the grid). The tuned
# PID at 0.8 ν_max (105.4 W: 0.794 / 0.914 / 0.285 m, 0.255 rad, 6.43 s) leaves it 0.012 m
# of z and 0.026 rad of θ to spare; a residual that bought 0.026 m of x and 0.14 s of t_s
# for up to 6.3 W would be beyond that PID (docs/training.md, "Towards the front";
# sweeps/residual_stiff_mid_wrench_ea.yaml).
base: results/ablation/residual_stiff_wrench_free_ea.yaml
name: residual-stiff-mid-wrench-ea
max_wall_time_s: 3300      # 55 min, seeding included: six runs side by side
demonstrations:
  demonstrator_twist_limit_scale: 0.75
env:
  residual: {twist_limit_scale: 0.75}
