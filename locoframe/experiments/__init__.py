"""locoframe.experiments"""
