"""locoframe.indicators"""
