"""locoframe"""
