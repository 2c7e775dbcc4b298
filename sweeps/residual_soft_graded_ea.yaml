# The learned twist limit on a base PID whose limit is graded by the distance to go
# (learning/config/pid_demo_soft_graded.yaml at ν_max × 0.75, min-power), at two energy
# weights, over seeds 1-3, six runs side by side, each evaluated on the grid: the graded
# base alone and the policy on it, against the min-power family's front.
name: residual-soft-graded-ea
base: [results/ablation/residual_soft_graded_twist_limit_energy_ea.yaml, results/ablation/residual_soft_graded_twist_limit_frugal_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
