"""Post-processing: figures of the paper from computed receptances and Green's functions."""
