"""YAML configuration: pydantic models (unknown keys refused) and their loading."""
