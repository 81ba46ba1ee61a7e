"""Equilibria of the hanging robot: MuJoCo settling, eq. 5 and its convex programs, KKT
refinement, cable shells, the uniqueness study."""
