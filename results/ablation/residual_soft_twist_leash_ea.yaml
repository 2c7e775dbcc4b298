# results/ablation/residual_soft_twist_ea.yaml with the actor on its leash, as in
# residual_stiff_wrench_ea.yaml: 0.3× the critics' learning rate and a pull w = 1 towards
# a_π = 0 until 200 k env steps (sweeps/residual_soft_twist_ea.yaml, seeds 1-3).
base: results/ablation/residual_soft_twist_ea.yaml
name: residual-soft-twist-leash-ea
demonstrations:
  actor_learning_rate_scale: 0.3
  bc_weight: 1.0
