"""The web interface (``baretether serve``): FastAPI app and its page."""
