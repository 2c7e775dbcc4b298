# The stiff residual in the twist space on the attitude-stiff PID at 0.7 ν_max with κ = 0.5,
# the actor on its leash (results/ablation/residual_stiff_twist_k05_ea.yaml) and free with
# the smoothness weight tripled (residual_stiff_twist_smooth_ea.yaml), over seeds 1-3,
# six runs side by side, each evaluated on the grid: is the learned part beyond the
# min-power PID family's front?
name: residual-stiff-twist-ea
base: [results/ablation/residual_stiff_twist_k05_ea.yaml, results/ablation/residual_stiff_twist_smooth_ea.yaml]
seeds: [1, 2, 3]
protocols: [grid]
cpus_per_trial: 0.33
