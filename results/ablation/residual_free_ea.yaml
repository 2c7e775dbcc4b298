# TQC-EA robust's residual with a freer actor, trained on the nominal vehicle: the actor
# at 0.3x the critics' learning rate (not 0.1x), its pull towards a_pi = 0 at w = 1 and
# gone by 200 k env steps (not w = 5 until 3 M), no randomised model (the delay stays).
# An attempt at the PID family's front (docs/training.md, "Towards the front";
# sweeps/residual_free_ea.yaml, seeds 1-3).
base: learning/config/train_tqc_ea_robust.yaml
name: residual-free-ea
demonstrations:
  actor_learning_rate_scale: 0.3
  bc_weight: 1.0
  bc_weight_until_env_steps: 200000
env:
  domain_randomization: false
