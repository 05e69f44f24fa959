"""locoframe.testing"""
