"""The independent setpoint checker: every trajectory is judged from its positions alone."""
