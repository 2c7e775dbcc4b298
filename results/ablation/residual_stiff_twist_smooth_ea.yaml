# The twist residual with κ = 0.5 and the actor free (results/ablation/residual_stiff_twist_ea.yaml
# with κ halved), eq. 5's smoothness weight α5 tripled (−0.8 → −2.4): a command that
# jumps from step to step costs three times what it did (docs/training.md, "Towards the
# front"; sweeps/residual_stiff_twist_ea.yaml).
base: results/ablation/residual_stiff_twist_ea.yaml
name: residual-stiff-twist-smooth-ea
max_wall_time_s: 3000      # 50 min, seeding included: six runs side by side
env:
  residual: {scale: 0.5}
  reward_weights: [-4.0, -4.0, -3.0, -1.7, -2.4, -0.15]
