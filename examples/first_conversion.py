"""A first conversion with rigidkit: a quaternion to a rotation matrix and
back, a half turn, and what happens with input that is not a rotation.

    python examples/first_conversion.py [W X Y Z]
"""

import sys

import numpy as np

import rigidkit as rk

np.set_printoptions(precision=17, suppress=False, floatmode="maxprec")

q_AB = np.array([float(x) for x in sys.argv[1:5]]) if len(sys.argv) >= 5 else np.array([0.5, 0.5, 0.5, 0.5])
print("quaternion q_AB (w, x, y, z):", q_AB)
R_AB = rk.matrix_from_quat(q_AB)
print("rotation matrix R_AB (columns: B's axes in A):")
print(R_AB)
print("is a rotation:", bool(rk.is_rotation(R_AB)))
print("back to the canonical quaternion (w >= 0):", rk.quat_from_matrix(R_AB))
print("x axis of B in A, R_AB @ [1, 0, 0]:", rk.matrix_apply(R_AB, [1.0, 0.0, 0.0]))

# A half turn about x, exactly: w = 0, and the sign is fixed by a documented rule.
print("half turn about x, from rotx(180 deg):", rk.quat_from_matrix(rk.rotx(180, degrees=True)))

# A matrix that is not a rotation is reported, not silently "fixed".
M = np.array([[1.0, 0.01, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
try:
    rk.quat_from_matrix(M)
except ValueError as err:
    print("error:", err)
R, distance = rk.project_to_rotation(M, return_distance=True)
print(f"nearest rotation is {float(distance):.3g} away (Frobenius); its quaternion:", rk.quat_from_matrix(R))
