# The wrench residual on the attitude-stiff PID at 0.75 ν_max
# (results/ablation/residual_stiff_mid_wrench_ea.yaml) with x's error weighted 1.5× and
# the attitude's 0.7×, α = (−6, −4, −3, −1.2, −0.8, −0.15): x is what the tuned PID at
# 0.8 ν_max is closer in, θ what the attitude-stiff PID has to spare against it.
base: results/ablation/residual_stiff_mid_wrench_ea.yaml
name: residual-stiff-mid-x-wrench-ea
env:
  reward_weights: [-6.0, -4.0, -3.0, -1.2, -0.8, -0.15]
