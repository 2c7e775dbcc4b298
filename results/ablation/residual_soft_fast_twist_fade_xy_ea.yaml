# results/ablation/residual_soft_fast_twist_fade_x_ea.yaml with y's error weighted 1.5× as
# well and the energy 3×, α = (-6, -6, -3, -1.7, -0.8, -0.9): weighting x alone bought x
# and t_s beyond the tuned ×0.8 PID and gave back y and watts. Three runs side by side
# for 25 min each, as many env steps as six for 50 (sweeps/residual_soft_fast_twist_fade_xy_ea.yaml).
base: results/ablation/residual_soft_fast_twist_fade_x_ea.yaml
name: residual-soft-fast-twist-fade-xy-ea
max_wall_time_s: 1500
env:
  reward_weights: [-6.0, -6.0, -3.0, -1.7, -0.8, -0.9]
