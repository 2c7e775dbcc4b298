# The wrench residual on the attitude-stiff PID at 1.1 ν_max
# (results/ablation/residual_stiff_fast_wrench_ea.yaml) with x's error weighted 1.5× and
# the attitude's 0.7×, α = (−6, −4, −3, −1.2, −0.8, −0.15): x is what every PID of the
# tuned family is closer in, θ what the attitude-stiff PID has to spare against them.
base: results/ablation/residual_stiff_fast_wrench_ea.yaml
name: residual-stiff-fast-x-wrench-ea
env:
  reward_weights: [-6.0, -4.0, -3.0, -1.2, -0.8, -0.15]
