"""hrspec.games: explicit turn-based arenas and products with automata (file formats of games
are in :mod:`hrspec.formats`)."""

from hrspec.games.arena import ENVIRONMENT, SYSTEM, Arena, arena_from_game_graph
from hrspec.games.product import DeterministicAutomaton, ProductGame, build_product_game

__all__ = ["Arena", "arena_from_game_graph", "SYSTEM", "ENVIRONMENT", "DeterministicAutomaton",
           "ProductGame", "build_product_game"]
