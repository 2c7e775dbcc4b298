# results/ablation/residual_soft_twist_ea.yaml with the correction faded out near the goal
# (env.residual.fade_radius: κ_eff = κ min(1, d / 0.5 m), so the hold within 0.5 m is the
# soft PID's own; on heave too the policy's chatter cost z) and acting on surge and sway
# only, heave flying the PID's command (sweeps/residual_soft_twist_fade_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_twist_ea.yaml
name: residual-soft-twist-fade-ea
env:
  residual: {fade_radius: 0.5, dofs: [surge, sway]}
