# Ablation (DAgger 24 + hinge, actor [400, 300]): results/ablation/seeded_stiff_d16_sat_pi400_hp.yaml
# with 24 DAgger iterations instead of 16; = train_tqc_hp.yaml, the shipped TQC-HP since
#. Its clone alone: results/ablation/clone_d24_sat_pi400_hp.yaml.
base: learning/config/train_tqc_hp.yaml
name: hp-seeded-stiff-d24-sat-pi400
