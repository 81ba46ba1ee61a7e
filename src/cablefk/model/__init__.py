"""The robot as a value (geometry, mass, IK, Jacobians) and the config loader with its checks."""
