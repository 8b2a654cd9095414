"""Bundled example mission files (read with ``importlib.resources``)."""
