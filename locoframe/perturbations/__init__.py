"""locoframe.perturbations"""
