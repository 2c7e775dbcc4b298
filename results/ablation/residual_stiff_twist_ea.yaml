# The freer stiff residual (results/ablation/residual_stiff_wrench_free_ea.yaml) acting on
# the twist the attitude-stiff PID's outer loop commands (env.residual.space: twist)
# instead of its wrench: ν_d = ν_d,PID + κ a_π ⊙ ν_max with κ = 1, so up to 2 × its
# ν_max × 0.7, tracked by the PID's inner loop and flown by min-power. The family's outer
# loop cruises at ν_max whatever the distance; a wrench residual can change that only by
# fighting the inner loop. Here the policy shapes the speed directly. Every seed chattered
# within 80 k env steps (docs/training.md, "Towards the front"); κ = 0.5 calms it
# (residual_stiff_twist_k05_ea.yaml, residual_stiff_twist_smooth_ea.yaml).
base: results/ablation/residual_stiff_wrench_free_ea.yaml
name: residual-stiff-twist-ea
max_wall_time_s: 3300      # 55 min, seeding included: six runs side by side
env:
  residual: {space: twist, scale: 1.0}
