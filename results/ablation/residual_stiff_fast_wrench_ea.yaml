# The wrench residual on the attitude-stiff PID with the actor let go
# (results/ablation/residual_stiff_wrench_free_ea.yaml) at 1.1 ν_max instead of 0.7
# (min-power: 131.9 W on the grid). Near the top of the family more ν_max buys little x;
# the residual may push x past what the PID's position loop asks for. An attempt at the
# min-power PID family's front from its fast end (docs/training.md, "Towards the front";
# sweeps/residual_stiff_fast_wrench_ea.yaml).
base: results/ablation/residual_stiff_wrench_free_ea.yaml
name: residual-stiff-fast-wrench-ea
max_wall_time_s: 3300      # 55 min, seeding included: six runs side by side
demonstrations:
  demonstrator_twist_limit_scale: 1.1
env:
  residual: {twist_limit_scale: 1.1}
