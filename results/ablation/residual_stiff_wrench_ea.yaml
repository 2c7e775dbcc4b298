# The wrench residual (results/ablation/residual_wrench_ea.yaml) on the attitude-stiff PID
# at 0.7 ν_max (learning/config/pid_demo_hp.yaml, min-power: 93.1 W on the grid), trained
# without delay (those gains chatter under it), and with eq. 5's energy weight α6 halved
# (-0.3 → -0.15) so that the policy may spend watts where they buy the most accuracy.
# An attempt at the min-power PID family's front (docs/training.md, "Towards the front";
# sweeps/residual_stiff_wrench_ea.yaml, seeds 1-3).
base: results/ablation/residual_wrench_ea.yaml
name: residual-stiff-wrench-ea
demonstrations:
  demonstrator_gains: learning/config/pid_demo_hp.yaml
env:
  residual: {gains: learning/config/pid_demo_hp.yaml}
  latency: null
  reward_weights: [-4.0, -4.0, -3.0, -1.7, -0.8, -0.15]
