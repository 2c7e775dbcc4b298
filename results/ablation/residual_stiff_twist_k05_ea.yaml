# The twist residual (results/ablation/residual_stiff_twist_ea.yaml) with κ = 0.5, not 1,
# and the actor on its leash again, as in results/ablation/residual_stiff_wrench_ea.yaml
# (0.3× the critics' learning rate, a pull w = 1 towards a_π = 0 until 200 k env steps):
# with κ = 1 and the actor free every seed chattered within 80 k env steps
# (docs/training.md, "Towards the front"; sweeps/residual_stiff_twist_ea.yaml).
base: results/ablation/residual_stiff_wrench_ea.yaml
name: residual-stiff-twist-k05-ea
max_wall_time_s: 3000      # 50 min, seeding included: six runs side by side
env:
  residual: {space: twist, scale: 0.5}
