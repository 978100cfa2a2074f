"""Shared pytest configuration: the episode plugin (``@pytest.mark.episodes``) and pytester."""

pytest_plugins = ["hri_sim.testing", "pytester"]
