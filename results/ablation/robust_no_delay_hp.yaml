# robust_steady_delay_hp.yaml trained without actuation delay: the controller compensates the
# delay at run time instead (controller_node --compensate-delay; sweeps/robust_levers.yaml).
base: results/ablation/robust_steady_delay_hp.yaml
name: robust-no-delay-hp
env:
  latency: null
