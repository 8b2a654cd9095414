"""Results, run folders and plots."""
