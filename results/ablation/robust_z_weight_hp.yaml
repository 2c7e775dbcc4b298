# robust_no_delay_hp.yaml with z weighted as x and y in eq. 5: α3 = -4 rather than Table I's
# -3 (sweeps/robust_weights_demo.yaml).
base: results/ablation/robust_no_delay_hp.yaml
name: robust-z-weight-hp
env:
  reward_weights: [-4.0, -4.0, -4.0, -1.8, -1.0, 0.0]
