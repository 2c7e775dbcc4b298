# Ablation (clone only): the seeding of the seeded-stiff bc 3 M row, one change (next line);
# here: the saturation hinge at 1 (bc_saturation_weight).
# 16 000 env steps, all before the actor's release, so the final policy is the clone.
# python -m controller_node.train --config results/ablation/clone_sat_hp.yaml --no-ship
base: learning/config/train_tqc_hp.yaml
name: hp-clone-sat
total_env_steps: 16000
net_arch: [256, 256]
demonstrations: {dagger_iterations: 8}
