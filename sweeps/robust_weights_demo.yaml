# Two more levers on the robust recipes (results/ablation/robust_*.yaml), each evaluated on
# the grid, the goal protocol and every robustness case (results/sweeps/robust-weights-demo.md):
# TQC-HP robust without delay and with z weighted as x and y, and TQC-EA robust seeded as
# TQC-HP is by TQC-HP robust's demonstrator at 0.6 ν_max.
name: robust-weights-demo
base: [results/ablation/robust_z_weight_hp.yaml, results/ablation/robust_stiff_demo_ea.yaml]
seeds: [1]
protocols: [grid, goals, robustness]
cpus_per_trial: 1
