"""locoframe.optimize"""
