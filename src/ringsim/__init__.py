"""ringsim: event-driven local shearing-box simulations of dense planetary rings."""

__version__ = "0.1.0"
