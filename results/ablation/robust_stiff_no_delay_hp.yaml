# robust_no_delay_hp.yaml seeded by the attitude-stiff PID (the paper recipe's demonstrator,
# z 0.272 m and θ 0.223 rad on the grid) instead of the delay-tolerant one: without delay in
# training its chatter under delay does not arise, and the controller compensates the delay
# at run time (controller_node --compensate-delay; sweeps/robust_stiff_no_delay_hp.yaml).
base: results/ablation/robust_no_delay_hp.yaml
name: robust-stiff-no-delay-hp
demonstrations:
  demonstrator_gains: learning/config/pid_demo_hp.yaml
