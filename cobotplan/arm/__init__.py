"""The arm: a URDF model (pinocchio, coal) that follows the tool's setpoints in joint space."""
