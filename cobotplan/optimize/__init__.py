"""Constrained optimisers: the problem, the algorithm and the termination kept apart."""
