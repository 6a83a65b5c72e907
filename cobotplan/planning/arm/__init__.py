"""The arm's planning: which route it follows, slowing, other poses, the arm repairs, the chain."""
