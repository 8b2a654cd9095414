"""The look of the HTML pages a run folder gets (its report, a compliance statement)."""

from __future__ import annotations

PAGE_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
table { border-collapse: collapse; margin-bottom: 1em; }
th, td { border-bottom: 1px solid #ddd; padding: 3px 10px; text-align: left; }
th { font-weight: 600; color: #444; }
pre { background: #f6f6f6; padding: 1em; overflow-x: auto; font-size: 85%; }
figure { margin: 1.5em 0; } img { max-width: 100%; }
"""
"""The look of every page a run folder gets (a run's report, a compliance statement)."""
