"""Gymnasium environments: the quadruped, its gait, leg kinematics and robot specs."""
