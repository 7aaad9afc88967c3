"""Controllers: design functions and the laws they produce."""

from .lqr import DEFAULT_WEIGHTS, LqrDesign, LqrWeights, design_lqr, lqr_gain, unified_objective

__all__ = ["DEFAULT_WEIGHTS", "LqrDesign", "LqrWeights", "design_lqr", "lqr_gain", "unified_objective"]
