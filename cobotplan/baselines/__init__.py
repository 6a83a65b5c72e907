"""Baselines that go through the same profiler, setpoints and verifier as the optimum."""
