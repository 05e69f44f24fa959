"""locoframe.analysis"""
