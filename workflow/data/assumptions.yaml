# Decisions where the paper (PAPER.md) is ambiguous. Rendered into reports/assumptions.md with
# the current value of each config key. `measured` says where the decision's effect shows.
intro: >
  Every open question of PAPER.md section 8 and every erratum, with what we decided, the config
  key that holds the decision (and the value this run used), and where its effect is measured.
  Change a key in config.yaml and `make reproduce` reruns only the rules that depend on it.
entries:
  - id: table1_anchors
    paper: "Sec. 4 (Table 1), erratum"
    question: "Printed a3 = a4 (a corner is missing) and a2 has the sign pattern of b3."
    decision: "Each anchor takes the xy sign pattern of its attachment: a 260 x 480 mm rectangle at z = 260 mm. The printed set is refused by Robot with a message pointing here."
    reason: "It is the only reading in which the cables do not cross and the home pose is symmetric; the alternative (keep a2, set a3 = (130, 240, 260)) crosses cables 2 and 3."
    keys: [robot.anchors]
    measured: "reports/table01_geometry.md (printed vs used)"
  - id: scale_mm
    paper: "Sec. 8 item 2"
    question: "Table 1 in mm gives a 0.26 x 0.48 x 0.26 m frame, which fits neither 'large workspace' nor '2 cm is acceptable'."
    decision: "Table 1 is read in mm as printed (m x 1e-3); the end-effector half-width is 10 mm."
    reason: "The printed unit says mm, and the 4 cm and 10 cm end-effector diameters only fit attachments of the order of 10 mm; reading cm would make a 20 cm end-effector."
    keys: [robot.attachments]
    measured: "reports/comparison.md (percent errors are relative to this workspace)"
  - id: frame
    paper: "Sec. 8 item 3"
    question: "Where the origin G is and whether z is up."
    decision: "z up, gravity along -z, origin on the floor below the centre of the anchor rectangle; anchors at z = 0.26 m, the end-effector hangs below them."
    reason: "The anchors have z = +260 mm, which only makes sense with z up and the EE below."
    keys: [robot.gravity]
    measured: "figures/fig08_robot_structure.png"
  - id: euler_order
    paper: "eq. 2, Sec. 3"
    question: "The order of the rotations (the printed matrix is damaged)."
    decision: "R = Rz(gamma) Ry(beta) Rx(alpha), fixed-axis X-Y-Z."
    reason: "It matches every surviving product term of the printed matrix; Rx Ry Rz and the transpose do not match rows 1 and 3 (tests/test_robot.py checks eq. 2 written out)."
    measured: "tests/test_robot.py"
  - id: signs_eq1_eq4_eq5
    paper: "Sec. 8 item 4"
    question: "Sign disagreements between eqs. 1 and 5; the direction of s_i in eq. 4; 'two-dimensional' c; the phi_j denominator of eq. 10."
    decision: "l_i = a_i - c - R b_i points from B_i to A_i; our Jacobian is J = -J_paper^T with dL/dt = J [v; omega]; c is a 3-D position; eq. 10 is normalised by the sum of the mu_j."
    reason: "These are the readings under which the equations are consistent with each other and with the geometry; tests check the Jacobian against finite differences."
    measured: "tests/test_robot.py"
  - id: eq5_objective
    paper: "eq. 5, Sec. 8 item 4"
    question: "The garbled objective min(arg_z(PE)) and whether the constraint ||l_i|| <= L_i allows slack cables."
    decision: "Minimise the height of the centre of mass subject to every cable no longer than its length (slack allowed)."
    reason: "That is the static equilibrium of a body on inextensible cables that can go slack: the text's own argument (a released EE settles at the lowest point)."
    measured: "reports/validation_equilibrium.md, reports/uniqueness.md"
