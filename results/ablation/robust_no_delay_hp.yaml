# train_tqc_hp_robust.yaml trained without actuation delay: the controller compensates the
# delay at run time instead (controller_node --compensate-delay; sweeps/robust_levers.yaml).
base: learning/config/train_tqc_hp_robust.yaml
name: robust-no-delay-hp
env:
  latency: null
