# Ablation (clone only): the seeding of the DAgger 16 + hinge row, one change: an actor of
# [400, 300] instead of [256, 256] (the critics stay [256, 256]).
# 16 000 env steps, all before the actor's release, so the final policy is the clone.
# python -m controller_node.train --config results/ablation/clone_d16_sat_pi400_hp.yaml --no-ship
base: learning/config/train_tqc_hp.yaml
name: hp-clone-d16-sat-pi400
total_env_steps: 16000
demonstrations: {dagger_iterations: 16}
