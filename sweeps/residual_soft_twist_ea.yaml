# The translational twist residual (κ = 1, dofs surge, sway, heave) on the soft-approach
# attitude-stiff PID at ν_max × 0.75 (learning/config/pid_demo_soft.yaml), the actor free
# (results/ablation/residual_soft_twist_ea.yaml) and on its leash
# (residual_soft_twist_leash_ea.yaml), over seeds 1-3, six runs side by side, each
# evaluated on the grid: beyond the min-power PID family's front, and beyond its base?
name: residual-soft-twist-ea
base: [results/ablation/residual_soft_twist_ea.yaml, results/ablation/residual_soft_twist_leash_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
