"""Batches of moves: tasks with their seeds and cache keys, the runners that execute them, the cache."""
