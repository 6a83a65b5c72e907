"""One move as a problem and its stages: seed, search, densify, fall back."""
