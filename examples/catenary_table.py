"""Solve a few sagging cables of a suspended CDPR and print their tensions and stiffnesses.

Run: ``python examples/catenary_table.py``. Each cable runs from an exit point at 3 m height
to the platform at 1 m; the table compares the sag-aware axial stiffness with the straight
spring EA/L0 at the same unstrained length.
"""

import cdpr_fast.catenary as cat
import numpy as np

G = 9.81
exit_point = np.array([-2.0, -1.8, 3.0])
attachments = np.array([[x, 0.0, 1.0] for x in (1.0, 0.5, 0.0, -0.5, -1.0)])
rho, ea = 0.1, 1e5  # kg/m, N
chord = np.linalg.norm(attachments - exit_point, axis=1)
l0 = chord * (1 - 2e-4)  # unstrained lengths: 0.02 % shorter than the chords
k, f = cat.stiffness(exit_point, attachments, l0, rho * G, ea)
e = (attachments - exit_point) / chord[:, None]
k_axial = np.einsum("ni,nij,nj->n", e, k, e)
print(
    f"{'chord [m]':>10} {'L0 [m]':>10} {'tension [N]':>12} {'k_axial [N/m]':>14} "
    f"{'EA/L0 [N/m]':>12} {'ratio':>7}"
)
for c, length, fb, ka in zip(chord, l0, f, k_axial, strict=True):
    print(
        f"{c:10.4f} {length:10.4f} {np.linalg.norm(fb):12.3f} {ka:14.1f} {ea / length:12.1f} "
        f"{ka / (ea / length):7.3f}"
    )
