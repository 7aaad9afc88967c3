"""Controllers: the interface of the sampled-data loop, design functions and the laws they produce."""

from .base import Controller, PassiveController, StateFeedbackController
from .lqr import (DEFAULT_WEIGHTS, LqrDesign, LqrWeights, design_discrete_lqr, design_lqr, lqr_gain,
                  unified_objective)

__all__ = ["Controller", "PassiveController", "StateFeedbackController", "DEFAULT_WEIGHTS", "LqrDesign",
           "LqrWeights", "design_discrete_lqr", "design_lqr", "lqr_gain", "unified_objective"]
