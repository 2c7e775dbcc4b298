# The translational twist residual on the soft-approach PID at ν_max × 0.75
# (learning/config/pid_demo_soft.yaml), faded out within 0.5 m of the goal and acting on
# surge and sway only (results/ablation/residual_soft_twist_fade_ea.yaml), with Table I's
# energy weight and with three times it (residual_soft_twist_fade_energy_ea.yaml), over
# seeds 1-3, six runs side by side, each evaluated on the grid: beyond the min-power PID
# family's front, and beyond its base?
name: residual-soft-twist-fade-ea
base: [results/ablation/residual_soft_twist_fade_ea.yaml, results/ablation/residual_soft_twist_fade_energy_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
