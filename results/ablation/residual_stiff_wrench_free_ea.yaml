# results/ablation/residual_stiff_wrench_ea.yaml with the actor let go: it learns at the
# critics' rate (not 0.3x) and nothing pulls it back towards a_π = 0 (bc_weight 0, not 1
# until 200 k env steps). Over 40 min the wrench residual on the attitude-stiff PID moved
# only 2 W from its base; this asks whether the actor's leash is what holds it there
# (docs/training.md, "Towards the front"; sweeps/residual_stiff_wrench_free_ea.yaml).
base: results/ablation/residual_stiff_wrench_ea.yaml
name: residual-stiff-wrench-free-ea
demonstrations:
  actor_learning_rate_scale: 1.0
  bc_weight: 0.0
