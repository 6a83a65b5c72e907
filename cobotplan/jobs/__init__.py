"""What the CLI runs: optimize, compare, check, verify, profile. Jobs compute and write; they never print."""
