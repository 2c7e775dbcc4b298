# Ablation (DAgger 16 + hinge, actor [400, 300]): results/ablation/seeded_stiff_d16_sat_hp.yaml with
# a wider actor (the critics stay [256, 256]); its clone alone: results/ablation/clone_d16_sat_pi400_hp.yaml.
base: learning/config/train_tqc_hp.yaml
name: hp-seeded-stiff-d16-sat-pi400
demonstrations: {dagger_iterations: 16}
