"""Keep-out shapes with signed distances, and clearance along paths."""
