# cablefk: the paper's setup. SI units throughout (m, kg, s, rad unless a key says _deg).
# Every decision where the paper is ambiguous is explained in reports/assumptions.md.

figures:                # poses used only for the drawings of Figs. 1 and 8
  example_position: [0.03, -0.04, 0.10]   # m, Fig. 1
  example_angles_deg: [10, -8, 15]        # alpha, beta, gamma in deg, Fig. 1
  home_position: [0.0, 0.0, 0.10]         # m, Fig. 8 (zero angles)

seed: 20261213          # root of every random draw (numpy Generator, spawned per use)
angle_limit_deg: 45     # reachable workspace: |alpha|, |beta|, |gamma| <= 45 deg (Sec. 3, eq. 5)

robot:
  # Table 1 in mm, converted to m. As printed:
  #   a1 = [-130, 240, 260]   a2 = [130, -240, 260]
  #   a3 = [-130, -240, 260]  a4 = [-130, -240, 260]   (a3 = a4: a corner is missing)
  # Erratum (PAPER.md section 4): each anchor takes the xy sign pattern of its attachment,
  # so the cables do not cross: a 260 x 480 mm rectangle at z = 260 mm.
  anchors:
    - [-0.130,  0.240, 0.260]
    - [ 0.130,  0.240, 0.260]
    - [ 0.130, -0.240, 0.260]
    - [-0.130, -0.240, 0.260]
  attachments:          # b_i in the EE frame, relative to the centre of mass (printed values)
    - [-0.010,  0.010, 0.0]
    - [ 0.010,  0.010, 0.0]
    - [ 0.010, -0.010, 0.0]
    - [-0.010, -0.010, 0.0]
  mass: 0.6             # kg
  inertia: [0.008, 0.008, 0.005]   # Ixx, Iyy, Izz about the centre of mass, kg m^2
  gravity: 9.81         # m/s^2, along -z
