"""Derive MOLA's estimated mass, inertia, added mass and damping from its hull.

No official MOLA hydrodynamic model is published; the only public model is an
unofficial Stonefish scenario (shared/data/vehicles/README.md). This script
turns the hull facts into the numbers in ``auvstack/vehicles/mola.yaml``; each
formula is written beside its number there. Run: ``python tools/derive_mola.py``.
"""

import math

RHO = 1025.0  # sea water, kg/m^3
G = 9.81

# Hull facts (Stonefish scenario).
R_HULL, L_HULL = 0.11, 0.60  # main foam cylinder along body x
R_TUBE, L_TUBE = 0.025, 0.60  # four foam tubes at (y, z) = (±0.225, ±0.2)
Y_TUBE, Z_TUBE = 0.225, 0.2
R_DISC, T_DISC, X_DISC = 0.11, 0.03, -0.335  # ballast disc

v_hull = math.pi * R_HULL**2 * L_HULL
v_tube = math.pi * R_TUBE**2 * L_TUBE
v_disc = math.pi * R_DISC**2 * T_DISC
volume = v_hull + 4 * v_tube + v_disc
buoyancy_margin = 0.01  # 1 % positive: the vehicle floats up slowly when unpowered
mass = RHO * volume / (1 + buoyancy_margin)
density = mass / volume  # mass spread like the displaced volume

m_hull, m_tube, m_disc = density * v_hull, density * v_tube, density * v_disc
# Solid cylinder inertias about each part's own centre, then parallel axes.
ix = 0.5 * m_hull * R_HULL**2 + 4 * (0.5 * m_tube * R_TUBE**2 + m_tube * (Y_TUBE**2 + Z_TUBE**2))
ix += 0.5 * m_disc * R_DISC**2
iy = m_hull * (3 * R_HULL**2 + L_HULL**2) / 12
iy += 4 * (m_tube * (3 * R_TUBE**2 + L_TUBE**2) / 12 + m_tube * Z_TUBE**2)
iy += m_disc * (3 * R_DISC**2 + T_DISC**2) / 12 + m_disc * X_DISC**2
iz = m_hull * (3 * R_HULL**2 + L_HULL**2) / 12
iz += 4 * (m_tube * (3 * R_TUBE**2 + L_TUBE**2) / 12 + m_tube * Y_TUBE**2)
iz += m_disc * (3 * R_DISC**2 + T_DISC**2) / 12 + m_disc * X_DISC**2

# Added mass of the main hull: prolate spheroid a = L/2, b = R (Fossen 2021 sec. 6.4 and Imlay 1961,
# Imlay 1961 / Lamb's k-factors), plus 2-D cross-flow added mass rho*pi*r^2 per metre of
# each tube for sway and heave, and the tubes' sway/heave added mass at their lever
# arms for roll.
a, b = L_HULL / 2, R_HULL
e = math.sqrt(1 - (b / a) ** 2)
lg = math.log((1 + e) / (1 - e))
alpha0 = 2 * (1 - e**2) / e**3 * (0.5 * lg - e)
beta0 = 1 / e**2 - (1 - e**2) / (2 * e**3) * lg
m_spheroid = 4 / 3 * math.pi * RHO * a * b**2
x_udot = -alpha0 / (2 - alpha0) * m_spheroid
y_vdot_hull = -beta0 / (2 - beta0) * m_spheroid
ca_tube = RHO * math.pi * R_TUBE**2 * L_TUBE  # per tube, cross flow
y_vdot = y_vdot_hull - 4 * ca_tube
z_wdot = y_vdot
k_pdot = -4 * ca_tube * (Y_TUBE**2 + Z_TUBE**2)
i_spheroid = m_spheroid * (a**2 + b**2) / 5
n_rdot_hull = -(1 / 5) * ((b**2 - a**2) ** 2 * (alpha0 - beta0)) / (
    2 * (b**2 - a**2) + (b**2 + a**2) * (beta0 - alpha0)
) * (4 / 3 * math.pi * RHO * a * b**2)
n_rdot = n_rdot_hull - 4 * ca_tube * L_TUBE**2 / 12
m_qdot = n_rdot

# Quadratic damping: -1/2 rho Cd A on projected areas (Fossen 2021 sec. 6.5).
CD_AXIAL, CD_CROSS = 0.9, 1.1
a_x = math.pi * R_HULL**2 + 4 * math.pi * R_TUBE**2 + 0.01  # + frame end plates
a_y = 2 * R_HULL * L_HULL + 2 * (2 * R_TUBE * L_TUBE)  # two tubes shadow the other two
a_z = a_y
x_uu = -0.5 * RHO * CD_AXIAL * a_x
y_vv = -0.5 * RHO * CD_CROSS * a_y
z_ww = -0.5 * RHO * CD_CROSS * a_z
# Rotational: strip theory, M = int 1/2 rho Cd D |x|^3 dx over the length.
strip = 2 * (L_HULL / 2) ** 4 / 4
m_qq = -0.5 * RHO * CD_CROSS * (2 * R_HULL + 4 * 2 * R_TUBE) * strip
n_rr = m_qq
k_pp = -4 * 0.5 * RHO * CD_CROSS * (2 * R_TUBE * L_TUBE) * (Y_TUBE**2 + Z_TUBE**2) ** 1.5

for name, value in [
    ("volume", volume), ("mass", mass), ("Ix", ix), ("Iy", iy), ("Iz", iz),
    ("X_udot", x_udot), ("Y_vdot", y_vdot), ("Z_wdot", z_wdot),
    ("K_pdot", k_pdot), ("M_qdot", m_qdot), ("N_rdot", n_rdot),
    ("X_uu", x_uu), ("Y_vv", y_vv), ("Z_ww", z_ww),
    ("K_pp", k_pp), ("M_qq", m_qq), ("N_rr", n_rr),
]:
    print(f"{name:8s} {value: .5g}")
