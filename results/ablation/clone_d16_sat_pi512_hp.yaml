# Ablation (clone only): the seeding of the DAgger 16 + hinge + [400, 300] actor row,
# one change: an actor of [512, 512] (the critics stay [256, 256]).
# 16 000 env steps, all before the actor's release, so the final policy is the clone.
# python -m controller_node.train --config results/ablation/clone_d16_sat_pi512_hp.yaml --no-ship
base: learning/config/train_tqc_hp.yaml
name: hp-clone-d16-sat-pi512
total_env_steps: 16000
net_arch:
  pi: [512, 512]
  qf: [256, 256]
demonstrations: {dagger_iterations: 16}
