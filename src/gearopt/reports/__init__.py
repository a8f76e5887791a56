"""HTML reports (plotly, one self-contained file): campaign, geometry and simulation reports."""
