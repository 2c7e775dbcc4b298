# results/ablation/residual_stiff_mid_xy_wrench_ea.yaml with the thrusters' watts weighed
# a third, α6 = −0.05: the tuned PID at 0.8 ν_max draws 6.3 W more than the residual's
# base, and the residual spent 3.6 W of it; this lets it spend the rest on x.
base: results/ablation/residual_stiff_mid_xy_wrench_ea.yaml
name: residual-stiff-mid-xy-cheap-wrench-ea
env:
  reward_weights: [-9.0, -5.0, -3.0, -1.2, -0.8, -0.05]
