"""Files (atomic writes), reports, figures, console rendering and quality indicators."""
