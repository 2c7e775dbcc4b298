# residual_free_ea.yaml with the error terms it lost weighted 1.5x: x, z and θ (α1, α3,
# α4), and the energy term α6 1.5x to hold its power; y's weight and the smoothness term
# as TQC-EA's (docs/training.md, "Towards the front"; sweeps/residual_free_weights_ea.yaml).
base: results/ablation/residual_free_ea.yaml
name: residual-free-weights-ea
env:
  reward_weights: [-6.0, -4.0, -4.5, -2.55, -0.8, -0.45]
