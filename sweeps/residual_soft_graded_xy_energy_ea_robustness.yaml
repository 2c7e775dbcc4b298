# The front recipe (results/ablation/residual_soft_graded_twist_limit_xy_energy_ea.yaml, the
# graded surge-and-sway twist limit at α6 -2.6) under every robustness case: the twelve
# seeds of its replication (sweeps/residual_soft_graded_xy_energy_ea_seeds.yaml), adopted from
# that sweep's folder, not trained again:
#   python -m learning.sweep sweeps/residual_soft_graded_xy_energy_ea_robustness.yaml --finished-only \
#     --adopt base-seed10=runs/sweeps/residual-soft-graded-xy-energy-ea-seeds/base-seed10
name: residual-soft-graded-xy-energy-ea-robustness
base: results/ablation/residual_soft_graded_twist_limit_xy_energy_ea.yaml
seeds: [10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21]
protocols: [robustness]
