"""The web lab: a FastAPI app (:func:`create_app`) and its static page.

Heavy imports (FastAPI, SQLAlchemy) happen only when this package is imported, which the
``rewardlab lab`` command does inside its body.
"""

from rewardlab.web.app import create_app
from rewardlab.web.settings import Settings

__all__ = ["Settings", "create_app"]
