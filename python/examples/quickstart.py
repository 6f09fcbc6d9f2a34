"""A first caging session in Python: cages of an object given as an array,
a vectorized query, and the independent checks on the best cage.

    PYTHONPATH=build/python python3 python/examples/quickstart.py
"""
import numpy as np

import caging

# A C-shaped polygon (the thesis's running example), counter-clockwise.
c_shape = caging.polygon(np.array([[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [4, 3], [4, 4], [0, 4]], dtype=float))

result = caging.cages(c_shape)  # two fingers, squeezing and stretching
print(f"{len(result.solution_sets)} solution sets")
for s in result.solution_sets[:3]:
    print(f"  set {s.id}: {s.mode}, critical value {s.critical_value:.4f}, quality {s.quality:.4f}")

# Where may two fingers go? Query many placements at once: an (N, 2, 2) array.
best = result.solution_sets[0]
rng = np.random.default_rng(1)
placements = best.representative + rng.normal(0.0, 0.05, (100, 2, 2))
answers = result.query(placements, invalid="skip")  # a finger inside the object: not valid, not an error
print(f"{int(answers.squeeze_caged.sum())} of {int(answers.valid.sum())} valid perturbed grasps are caged (squeeze)")

# The independent checks (when the build has them): the OMPL escape search
# tries to break the cage; the physics shakes it within its tolerance.
if hasattr(caging, "crosscheck"):
    check = caging.crosscheck(result, time=0.2)
    print(f"crosscheck: {sum(c['consistency'] == 'pass' for c in check.cages)} of {len(check.cages)} consistent")
if hasattr(caging, "validate"):
    physics = caging.validate(result, cage=best.id, trials=2, seconds=0.5, engine="mujoco")
    print(f"physics: {physics.summary['escapes_within_tolerance']} escapes within tolerance")
