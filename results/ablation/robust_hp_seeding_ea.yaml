# robust_tuned_demo_ea.yaml seeded as TQC-HP is: 24 DAgger iterations with the saturation
# hinge, a [400, 300] actor, and the demonstration pull w falling to 0 at 3 M env steps
# rather than 1 M (sweeps/robust_levers.yaml).
base: results/ablation/robust_tuned_demo_ea.yaml
name: robust-hp-seeding-ea
net_arch: {pi: [400, 300], qf: [256, 256]}
demonstrations:
  dagger_iterations: 24
  bc_saturation_weight: 1.0
  bc_weight_until_env_steps: 3000000
