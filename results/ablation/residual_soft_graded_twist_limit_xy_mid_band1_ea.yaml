# results/ablation/residual_soft_graded_twist_limit_xy_mid_ea.yaml (α6 -2.9) with a price of
# 1 on each step outside the settling bands (env.band_penalty), which t_s waits out and
# eq. 5's squared errors hardly charge near the band. 40 min each, six runs side by side
# (sweeps/residual_soft_graded_xy_band_ea.yaml).
base: results/ablation/residual_soft_graded_twist_limit_xy_mid_ea.yaml
name: residual-soft-graded-twist-limit-xy-mid-band1-ea
env:
  band_penalty: 1.0
