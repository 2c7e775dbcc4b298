# Ablation (clone only): the seeding of the DAgger 16 + hinge + [400, 300] actor row, one
# change: 24 DAgger iterations instead of 16 (the shipped TQC-HP's seeding).
# 16 000 env steps, all before the actor's release, so the final policy is the clone.
# python -m controller_node.train --config results/ablation/clone_d24_sat_pi400_hp.yaml --no-ship
base: learning/config/train_tqc_hp.yaml
name: hp-clone-d24-sat-pi400
total_env_steps: 16000
