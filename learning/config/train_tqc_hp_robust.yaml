# TQC-HP for model mismatch (shipped as tqc-hp-robust; = results/ablation/residual_hp.yaml,
# the last of its ablation rows; sweeps/residual_tqc_hp.yaml runs it over seeds 1-3;
# docs/training.md, "Residual policies"). The policy is a residual on the delay-tolerant
# attitude-stiff PID: the thrusters fly a = clip(a_PID + 0.5 a_π, -1, 1) and the policy
# observes a_PID (controller_node/residual.py). At a_π = 0 it is that PID, which settles
# in every robustness case; TQC learns the correction on a vehicle drawn anew every
# episode, with a steady actuation delay, observing its pose-error integral as well.
base: learning/config/train_tqc_hp.yaml
name: tqc-hp-robust
max_wall_time_s: 2400      # 40 min, seeding included
demonstrations:
  # The PID's own flights label a_π = 0 everywhere: they seed the replay buffer, and
  # cloning them sets the actor to a_π ≈ 0 with σ ≈ 0.14; no DAgger, nothing else to learn.
  episodes_per_env: 2
  dagger_iterations: 0
  bc_steps: 2000
  bc_saturation_weight: 0.0
  bc_weight: 5.0           # the pull towards a_π = 0, weaker than a clone's: the PID is exact
  # The attitude-stiff PID's doubled angular inner loop chatters under 20-50 ms of delay
  # (1140 W against 131 W): this one stiffens the angular outer loop and heave only
  # (learning/pid_demonstrator.py --inner-angular 1 --inner-heave 1.5; docs/training.md).
  demonstrator_gains: learning/config/pid_demo_hp_robust.yaml
env:
  residual: {gains: learning/config/pid_demo_hp_robust.yaml, scale: 0.5}
  observation: integral          # + the pose-error integral near the goal (controller_node/task.py)
  domain_randomization: true     # a new model every episode, demonstrations included
  randomization: {mass: 0.15, buoyancy: 0.15, damping: 0.15, thrust: 0.15,
                  current: 0.2, failed_thruster: 0.2}
  # A steady delay per episode, 0-40 ms, plus 0-10 ms of jitter per step: a delay drawn
  # anew every step averages out, and a policy trained on it chatters at a steady 40-50 ms
  # (results/ablation/robust_step_delay_hp.yaml).
  latency: {delay_s: [0.0, 0.04], jitter_s: 0.01}
