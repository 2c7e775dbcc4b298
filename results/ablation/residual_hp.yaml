# TQC-HP as a residual on its demonstrator PID (controller_node/residual.py): the robust
# TQC-HP recipe of robust_steady_delay_hp.yaml (randomised vehicle, steady delay, integral
# observation), the policy flying a = clip(a_PID + 0.5 a_π, -1, 1) on top of the
# delay-tolerant attitude-stiff PID instead of a clone of it (= the shipped
# learning/config/train_tqc_hp_robust.yaml; sweeps/residual_tqc_hp.yaml, seeds 1-3). At
# a_π = 0 it is that PID (z 0.278 m, θ 0.232 rad, t_s 6.00 s on the grid), so nothing is
# lost to cloning (docs/training.md, "Residual policies").
base: results/ablation/robust_steady_delay_hp.yaml
name: residual-hp
max_wall_time_s: 2400      # 40 min, seeding included
demonstrations:
  # The PID's own flights label a_π = 0 everywhere: they seed the replay buffer, and
  # cloning them sets the actor to a_π ≈ 0 with σ ≈ 0.14; no DAgger, nothing else to learn.
  episodes_per_env: 2
  dagger_iterations: 0
  bc_steps: 2000
  bc_saturation_weight: 0.0
  bc_weight: 5.0           # the pull towards a_π = 0, weaker than a clone's: the PID is exact
env:
  residual: {gains: learning/config/pid_demo_hp_robust.yaml, scale: 0.5}
