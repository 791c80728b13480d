"""The infinite periodically supported track (paper Section 2.1, MODEL.md section 1)."""
