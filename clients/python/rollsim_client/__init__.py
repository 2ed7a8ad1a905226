# SPDX-License-Identifier: MIT
"""Client of the rollsim study service (rollsim-server's REST API); standard library only."""
from .client import Client
from .errors import ApiError

__all__ = ["Client", "ApiError"]
