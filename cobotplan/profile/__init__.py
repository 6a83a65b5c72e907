"""Jerk-limited velocity profiling along a path: V_lim, critical points, S-curves, setpoints."""
