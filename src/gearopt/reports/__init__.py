"""HTML reports (plotly, one self-contained file each) read from results: the campaign report,
the geometry, simulation (with its mechanics and lateral-film views), ripple, operating-map and
groove-campaign reports, and their shared HTML helpers."""
