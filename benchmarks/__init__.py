"""Performance scripts; each prints one JSON object (see DESIGN.md section 7)."""
