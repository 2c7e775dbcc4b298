# TQC-EA beyond the PID family's power-accuracy front (shipped as tqc-ea-front; docs/training.md,
# "Towards the front"). A residual on the graded PID (learning/config/pid_demo_soft_graded.yaml):
# the policy sets surge's and sway's speed limits, 2^(a_π) × the base's graded ν_max, the PID's
# inner loop and min-power allocation fly them; reward the paper's TQC-EA with α6 = -2.6
# (results/ablation/residual_soft_graded_twist_limit_xy_energy_ea.yaml, the end of its
# ablation chain). Trained on the base at ν_max × 0.75 for 40 min; the shipped copy flies that
# base at × 0.735, where the mean of the recipe's twelve kept seeds draws 100.8 W (-25.4 %)
# and beats the tuned ×0.8 PID (min-power) in all five metrics. Seed 16, one of the two seeds
# that do both on their own, from the replication sweep
# (sweeps/residual_soft_graded_xy_energy_ea_seeds.yaml). Its base's inner loop, the
# attitude-stiff PID's, chatters at 14 ms or more of uncompensated actuation delay, so the
# shipped copy records 35 ms of compensation, what controller_node flies by default
# (--compensate-delay auto; launch/hardware.yaml's one setting):
#   make ship-policy POLICY=ea_front ARGS="--out runs/sweeps/residual-soft-graded-xy-energy-ea-seeds/base-seed16"
base: results/ablation/residual_soft_graded_twist_limit_xy_energy_ea.yaml
name: tqc-ea-front
seed: 16
ship_base_twist_limit_scale: 0.735
ship_compensate_delay_s: 0.035
