"""locoframe.controllers"""
